#!/usr/bin/python3
"""The figures and the table of docs/tuning.md: what each weight and bound does, measured.

Usage::

    PYTHONPATH=build/python /usr/bin/python3 -m cpwalk.tuning OUT_DIR [--quick] [--format png]

Every experiment takes one shipped scenario on the ideal robot (``sim="lipm"``), changes one
setting to a few values (the default among them) and runs the closed loop for each. It writes one
figure per experiment (``OUT_DIR/tuning_<name>.<fmt>``: the signal the setting acts on against
time, one line per value) and ``OUT_DIR/tuning.md`` with a table of measured numbers per value.
``--quick`` runs shorter scenarios and two values per experiment (the tests use it).

Measured numbers (all from the log of the run):

- ``fell``: the run ended with a fall.
- ``cp_peak``: largest distance (m) after the push between the capture point and the capture
  point of the same run without the push (push experiments).
- ``zmp_excursion``: largest distance (m) of the ZMP reference from the centre of the stance sole
  in single support (how much of the sole the controller uses).
- ``step_adjust``: largest change (m) of the feet's relative position (left minus right sole
  centre) compared with the run without the push: how much the steps were adjusted.
- ``stagger_end``: fore-aft offset (m) between the feet at the end of the run, compared with the
  run without the push (the cost has no term that brings the feet back side by side).
- ``vx_err``, ``wz_err``: RMS (m/s, rad/s) of the stride-averaged velocity minus the command,
  after the first 2 s of each command segment.
- ``zmp_rate``: RMS of the ZMP reference's change per cycle (m).
- ``cycle_us``: median controller cycle (µs) on this machine (varies with load).
"""

import argparse
import math
import os
import sys

if __name__ == "__main__":
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import numpy as np

import cpwalk
from cpwalk import plot as cplot

__all__ = ["EXPERIMENTS", "run_experiment", "main"]


def _scenario_dir():
    found = cpwalk.find_data_file("scenarios/table1.yaml")
    if found:
        return os.path.dirname(found)
    here = os.path.dirname(os.path.abspath(__file__))
    for p in (os.path.join(here, "..", "..", "scenarios"),
              os.path.join(here, "..", "..", "..", "scenarios")):
        if os.path.isfile(os.path.join(p, "table1.yaml")):
            return os.path.abspath(p)
    raise FileNotFoundError("cpwalk.tuning: the shipped scenarios/ directory was not found")


# One experiment: a scenario, a dotted settings path, values (default first in the list of the
# quick mode), the signal to draw and whether the push baseline is needed.
EXPERIMENTS = [
    dict(name="cp_tracking", scenario="push_forward", path="controller.weights.cp_tracking",
         values=[0.3, 1.5, 7.5], quick=[1.5, 7.5], symbol="γ", signal="cp_x",
         what="CP tracking weight γ (eq. 23): how hard the plan pulls the capture point back "
              "onto its reference"),
    dict(name="zmp_variation", scenario="push_forward", path="controller.weights.zmp_variation",
         values=[0.02, 0.2, 2.0], quick=[0.2, 2.0], symbol="κ", signal="zmp_ref_x",
         what="ZMP variation weight κ (eq. 23): smoothness of the ZMP reference"),
    dict(name="com_velocity", scenario="table1", path="controller.weights.com_velocity",
         values=[0.08, 0.8, 8.0], quick=[0.8, 8.0], symbol="β", signal="vx",
         what="stride-averaged CoM velocity weight β (eq. 7): velocity tracking"),
    dict(name="yaw_rate", scenario="turn_in_place", path="controller.weights.yaw_rate",
         values=[0.1, 1.0, 10.0], quick=[1.0, 10.0], symbol="α_θ", signal="wz",
         what="yaw-rate weight α_θ (eq. 7) of the orientation QP"),
    dict(name="max_forward", scenario="push_forward", path="controller.step_bounds.max_forward",
         values=[0.06, 0.10, 0.15], quick=[0.15, 0.06], symbol="l_x", signal="feet_x",
         impulse=14.0,
         # the velocity limit must stay reachable by the bound (validated): vx·T_sp ≤ l_x
         couple=lambda sc, v: setattr(sc.controller.velocity_limits, "vx", min(
             sc.controller.velocity_limits.vx, v / sc.controller.step_duration)),
         what="step-length bound l_x (eq. 26) under a 14 N·s forward push"),
    dict(name="cop_margin", scenario="push_forward", path="controller.cop_margin",
         values=[0.0, 0.005, 0.02], quick=[0.005, 0.02], symbol="margin", signal="zmp_ref_x",
         what="CoP margin: how far inside the sole edge the ZMP reference must stay"),
    dict(name="steps_in_horizon", scenario="push_forward", path="controller.steps_in_horizon",
         values=[3, 4, 6, 8], quick=[4, 3], symbol="m", signal="cp_x",
         what="footsteps in the horizon m (horizon length m·T_sp)"),
]


def _set(obj, dotted, value, couple=None):
    if couple is not None:
        couple(obj, value)
    parts = dotted.split(".")
    for p in parts[:-1]:
        obj = getattr(obj, p)
    setattr(obj, parts[-1], type(getattr(obj, parts[-1]))(value))


def _load(exp, quick):
    sc = cpwalk.Scenario.load(os.path.join(_scenario_dir(), exp["scenario"] + ".yaml"))
    # The page was measured with fixed step timing (before the step timing adaptation became the
    # default, issue 17): with it a 14 N·s push is recovered with l_x = 0.06 m too. Kept until the
    # page is re-measured.
    sc.controller.step_timing_adaptation = False
    if "impulse" in exp and sc.pushes:
        p = sc.pushes[0]
        imp = list(p.impulse)
        n = math.hypot(imp[0], imp[1])
        p.impulse = [exp["impulse"] * imp[0] / n, exp["impulse"] * imp[1] / n, 0.0]
        sc.pushes = [p]
    if quick:
        sc.duration = min(sc.duration, 7.0 if sc.pushes else 6.0)
        sc.commands = [c for c in sc.commands if c.t < sc.duration]
    return sc


def _stance_centre(log):
    left = log["support"] == 0
    x = np.where(left, log["lfoot_x"], log["rfoot_x"])
    y = np.where(left, log["lfoot_y"], log["rfoot_y"])
    return x, y


def _metrics(log, summary, push_t, baseline, step_duration):
    t = log["t"]
    m = {"fell": bool(summary["fallen"]), "cycle_us": float(summary["cycle_us"]["median"])}
    single = (log["support"] == 0) | (log["support"] == 1)
    sx, sy = _stance_centre(log)
    ex = np.hypot(log["zmp_ref_x"] - sx, log["zmp_ref_y"] - sy)
    m["zmp_excursion"] = float(np.max(ex[single])) if np.any(single) else 0.0
    m["zmp_rate"] = float(np.sqrt(np.mean(np.diff(log["zmp_ref_x"]) ** 2 +
                                          np.diff(log["zmp_ref_y"]) ** 2)))
    valid, vx, vy, wz = cplot.stride_averaged_velocity(t, log["com_x"], log["com_y"], log["yaw"],
                                                       step_duration)
    # after the first 2 s of each command segment
    change = np.concatenate(([True], (np.diff(log["cmd_vx"]) != 0) | (np.diff(log["cmd_vy"]) != 0)
                             | (np.diff(log["cmd_wz"]) != 0)))
    seg_start = np.maximum.accumulate(np.where(change, t, -np.inf))
    ok = valid & (t - seg_start >= 2.0) & (log["fallen"] == 0)
    if push_t is not None:
        ok &= (t < push_t) | (t > push_t + 3.0)
    if np.any(ok):
        m["vx_err"] = float(np.sqrt(np.mean((vx[ok] - log["sat_vx"][ok]) ** 2)))
        m["wz_err"] = float(np.sqrt(np.mean((wz[ok] - log["sat_wz"][ok]) ** 2)))
    if push_t is not None and baseline is not None:
        n = min(len(t), len(baseline["t"]))
        after = t[:n] >= push_t

        def rel(lg):  # the feet's relative position (left minus right sole centre)
            return (None, None, lg["lfoot_x"][:n] - lg["rfoot_x"][:n],
                    lg["lfoot_y"][:n] - lg["rfoot_y"][:n])

        _, _, fx, fy = rel(log)
        _, _, gx, gy = rel(baseline)
        d = np.hypot(log["cp_x"][:n] - baseline["cp_x"][:n], log["cp_y"][:n] - baseline["cp_y"][:n])
        m["cp_peak"] = float(np.max(d[after]))
        m["stagger_end"] = float(abs(fx[-1] - gx[-1]))
        m["step_adjust"] = float(np.max(np.hypot(fx - gx, fy - gy)[after]))
    return m


def run_experiment(exp, quick=False):
    """Runs one experiment; returns ``[(value, log, metrics), ...]`` in the order of the values."""
    values = exp["quick"] if quick else exp["values"]
    rows = []
    base_sc = _load(exp, quick)
    push_t = base_sc.pushes[0].t if base_sc.pushes else None
    for v in values:
        sc = _load(exp, quick)
        _set(sc, exp["path"], v, exp.get("couple"))
        log = cpwalk.run_scenario(sc)
        baseline = None
        if push_t is not None:
            nb = _load(exp, quick)
            _set(nb, exp["path"], v, exp.get("couple"))
            nb.pushes = []
            baseline = cpwalk.run_scenario(nb)
        rows.append((v, log, _metrics(log, log["summary"], push_t, baseline,
                                      sc.controller.step_duration)))
    return rows


def _figure(exp, rows, step_duration, out_path):
    fig = cplot._new_figure((8.0, 3.6))
    ax = fig.add_subplot(1, 1, 1)
    sig = exp["signal"]
    for v, log, m in rows:
        t = log["t"]
        label = f"{exp['symbol']} = {v:g}" + (" (fell)" if m["fell"] else "")
        if sig in ("vx", "wz"):
            valid, vx, vy, wz = cplot.stride_averaged_velocity(t, log["com_x"], log["com_y"],
                                                               log["yaw"], step_duration)
            y = vx if sig == "vx" else wz
        elif sig == "feet_x":
            y = np.maximum(log["lfoot_x"], log["rfoot_x"])
        else:
            y = log[sig]
        ax.plot(t, y, lw=1.2, label=label)
    t0 = rows[0][1]["t"]
    if sig == "vx":
        ax.plot(t0, rows[0][1]["sat_vx"], "k--", lw=0.8, label="command")
        ax.set_ylabel("stride-avg. vx (m/s)")
    elif sig == "wz":
        ax.plot(t0, rows[0][1]["sat_wz"], "k--", lw=0.8, label="command")
        ax.set_ylabel("stride-avg. yaw rate (rad/s)")
    elif sig == "feet_x":
        ax.set_ylabel("front foot x (m)")
    else:
        ax.set_ylabel(sig.replace("_", " ") + " (m)")
    summ = rows[0][1]["summary"]
    for p in summ.get("pushes", []):
        ax.axvline(p["t"], color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("t (s)")
    ax.set_title(exp["what"], fontsize=9)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out_path)


COLUMNS = ("fell", "cp_peak", "zmp_excursion", "step_adjust", "stagger_end", "vx_err", "wz_err",
           "zmp_rate", "cycle_us")


def _fmt(key, v):
    if v is None:
        return "–"
    if key == "fell":
        return "yes" if v else "no"
    if key == "cycle_us":
        return f"{v:.0f}"
    if key in ("vx_err", "wz_err"):
        return f"{v:.4f}"
    return f"{v:.3f}"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m cpwalk.tuning", description=__doc__.split("\n")[0])
    ap.add_argument("out", help="output directory")
    ap.add_argument("--quick", action="store_true", help="short runs, two values per setting")
    ap.add_argument("--format", default="png", choices=("png", "svg", "pdf"))
    ap.add_argument("--only", nargs="*", help="names of the experiments to run (default: all)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    lines = []
    for exp in EXPERIMENTS:
        if a.only and exp["name"] not in a.only:
            continue
        rows = run_experiment(exp, a.quick)
        sc = _load(exp, a.quick)
        fig_path = os.path.join(a.out, f"tuning_{exp['name']}.{a.format}")
        _figure(exp, rows, sc.controller.step_duration, fig_path)
        print(fig_path, flush=True)
        used = [c for c in COLUMNS if any(c in m for _, _, m in rows)]
        lines.append(f"### `{exp['path']}` on `{exp['scenario']}`"
                     + (f" ({exp['impulse']:g} N·s)" if "impulse" in exp else ""))
        lines.append("")
        lines.append("| value | " + " | ".join(used) + " |")
        lines.append("|---" * (len(used) + 1) + "|")
        for v, _, m in rows:
            lines.append(f"| {v:g} | " + " | ".join(_fmt(c, m.get(c)) for c in used) + " |")
        lines.append("")
    with open(os.path.join(a.out, "tuning.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines))
    print(os.path.join(a.out, "tuning.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
