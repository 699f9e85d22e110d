#!/usr/bin/python3
"""Faults at scale (issue 18 §3): every model error × every sensor fault, each with a push grid,
on both robots; the survival matrix and the worst combinations.

Usage::

    PYTHONPATH=build/python /usr/bin/python3 -m cpwalk.faults_product OUT_DIR \\
        [--sim lipm mujoco] [--jobs 2]

Each run steps in place (``push_forward.yaml``'s command and timing, 8 s) with one model error
(rows), one sensor fault (columns) and one push of the grid (``PUSHES``: forward, backward, left
and right, 5 and 8 N·s over 0.05 s in the middle of a single-support phase). A cell of the matrix
is the share of the grid's pushes survived (no fall). It writes ``OUT_DIR/product.json`` (one
record per run) and ``OUT_DIR/product.md`` (a matrix per robot and the worst combinations:
the cells that lose the most pushes against the same sensor fault without a model error).
784 runs (336 on the ideal robot, 448 on the full robot); on 2 cores the ideal robot takes
about 20 s, the full robot about 10 minutes. ``tests/python/test_faults_product.py`` re-runs a
sample of the claims of ``docs/faults_product.json``.

Model errors ("actual" is the simulated robot, "model" what the controller believes; the
settings are the plants' ``ModelErrors`` and ``mujoco.friction``, docs/scenarios.md): mass ±20 %
(``mass_scale``), CoM height ±10 % (``com_height_scale``), sole–floor friction 0.4 and 1.0
(the full robot only: the ideal robot has no friction), soles 1 cm narrower than the
controller's polygon (``sole_width_error``). Sensor faults (``MeasurementFaults``): CoM velocity
noise 0.02 m/s, a 1 cm forward bias of the measured CoM, one and two cycles of delay (and two
with the controller's ``measurement_delay_cycles`` compensation), the estimate frozen for 3 cycles
just after the push.
"""

import argparse
import json
import multiprocessing
import os
import sys

if __name__ == "__main__":
    _here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import cpwalk

__all__ = ["MODEL_ERRORS", "SENSOR_FAULTS", "PUSHES", "run_case", "main"]

PUSH_TIME = 4.135  # the middle of the 7th step's single support (push_forward.yaml)
DURATION = 8.0

# name -> (description, {key: value} of the plant's section, or None where not applicable)
MODEL_ERRORS = {
    "none": ("no model error", {}),
    "mass_-20%": ("mass 20 % below the model", {"mass_scale": 0.8}),
    "mass_+20%": ("mass 20 % above the model", {"mass_scale": 1.2}),
    "com_height_-10%": ("CoM height 10 % below the model", {"com_height_scale": 0.9}),
    "com_height_+10%": ("CoM height 10 % above the model", {"com_height_scale": 1.1}),
    "friction_0.4": ("sole friction 0.4", {"friction": 0.4}),
    "friction_1.0": ("sole friction 1.0", {"friction": 1.0}),
    "sole_-1cm": ("soles 1 cm narrower than the model", {"sole_width_error": 0.01}),
}
MUJOCO_ONLY = {"friction"}

SENSOR_FAULTS = {
    "none": ("no sensor fault", {}),
    "noise": ("CoM velocity noise 0.02 m/s", {"noise_com_velocity": 0.02}),
    "bias": ("CoM biased 1 cm forward", {"bias_com_x": 0.01}),
    "delay_1": ("1 cycle of delay", {"delay_cycles": 1}),
    "delay_2": ("2 cycles of delay", {"delay_cycles": 2}),
    "delay_2_compensated": ("2 cycles of delay, compensated",
                            {"delay_cycles": 2, "controller.measurement_delay_cycles": 2}),
    "frozen": ("estimate frozen 3 cycles after the push",
               {"freeze_time": PUSH_TIME + 0.08, "freeze_cycles": 3}),
}

# name -> impulse (N·s, world frame)
PUSHES = {f"{d}_{m}": (m * x, m * y) for m in (5, 8)
          for d, (x, y) in {"forward": (1, 0), "backward": (-1, 0),
                            "left": (0, 1), "right": (0, -1)}.items()}


def applies(sim, model_error):
    keys = MODEL_ERRORS[model_error][1]
    return sim == "mujoco" or not (set(keys) & MUJOCO_ONLY)


def _scenario(sim, model_error, fault, push):
    path = cpwalk.find_data_file("scenarios/push_forward.yaml")
    if not path:
        raise FileNotFoundError("cpwalk.faults_product: scenarios/push_forward.yaml not found")
    sc = cpwalk.Scenario.load(path)
    # The claims (docs/faults_product.json) were measured with fixed step timing, before the step
    # timing adaptation became the default (issue 17; with it some falls are survived, e.g. the
    # full robot's delay_2 with left_5). Kept until the product is re-measured.
    sc.controller.step_timing_adaptation = False
    sc.duration = DURATION
    p = cpwalk.Push()
    p.t, p.duration = PUSH_TIME, 0.05
    p.impulse = [PUSHES[push][0], PUSHES[push][1], 0.0]
    sc.pushes = [p]
    for key, value in {**MODEL_ERRORS[model_error][1], **SENSOR_FAULTS[fault][1]}.items():
        # "section.key" names another section of the scenario; a plain key the plant's section
        name, section = key, getattr(sc, sim)
        if "." in key:
            part, name = key.split(".")
            section = getattr(sc, part)
        setattr(section, name, type(getattr(section, name))(value))
    return sc


def run_case(sim, model_error, fault, push):
    """Runs one combination; returns its record (a dict)."""
    log = cpwalk.run_scenario(_scenario(sim, model_error, fault, push), sim=sim)
    s = log["summary"]
    return {"sim": sim, "model_error": model_error, "fault": fault, "push": push,
            "survived": not s["fallen"], "fall_time": s["fall_time"]}


def _run(args):
    return run_case(*args)


def _share(records, sim, me, sf):
    rs = [r for r in records if (r["sim"], r["model_error"], r["fault"]) == (sim, me, sf)]
    return sum(r["survived"] for r in rs) / len(rs) if rs else None


def _matrix(records, sim):
    lines = [f"**{'ideal robot (lipm)' if sim == 'lipm' else 'full robot (mujoco)'}**: share of "
             f"the {len(PUSHES)} pushes survived", "",
             "| model error | " + " | ".join(d for d, _ in SENSOR_FAULTS.values()) + " |",
             "|---" * (1 + len(SENSOR_FAULTS)) + "|"]
    for me, (desc, _) in MODEL_ERRORS.items():
        cells = []
        for sf in SENSOR_FAULTS:
            v = _share(records, sim, me, sf)
            cells.append("n/a" if v is None else f"{v:.2f}")
        lines.append(f"| {desc} | " + " | ".join(cells) + " |")
    return lines


def _worst(records, sim, n=5):
    rows = []
    for me in MODEL_ERRORS:
        for sf in SENSOR_FAULTS:
            v, ref = _share(records, sim, me, sf), _share(records, sim, "none", sf)
            if v is not None and me != "none":
                rows.append((v - ref, me, sf, v, ref))
    rows.sort()
    out = [f"Worst combinations ({sim}): pushes lost against the same sensor fault alone", "",
           "| model error | sensor fault | survived | without the model error |",
           "|---|---|---|---|"]
    for d, me, sf, v, ref in rows[:n]:
        out.append(f"| {MODEL_ERRORS[me][0]} | {SENSOR_FAULTS[sf][0]} | {v:.2f} | {ref:.2f} |")
    return out


def table(records, sims):
    lines = []
    for sim in sims:
        lines += _matrix(records, sim) + [""] + _worst(records, sim) + [""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m cpwalk.faults_product",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("out", help="output directory")
    ap.add_argument("--sim", nargs="+", default=["lipm", "mujoco"], choices=("lipm", "mujoco"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel runs")
    a = ap.parse_args(argv)
    sims = [s for s in a.sim if s != "mujoco" or cpwalk.HAVE_MUJOCO]
    os.makedirs(a.out, exist_ok=True)
    cases = [(sim, me, sf, p) for sim in sims for me in MODEL_ERRORS if applies(sim, me)
             for sf in SENSOR_FAULTS for p in PUSHES]
    with multiprocessing.Pool(max(1, a.jobs)) as pool:
        records = pool.map(_run, cases, chunksize=4)
    with open(os.path.join(a.out, "product.json"), "w", encoding="utf-8") as f:
        json.dump({"records": records}, f, indent=0)
    with open(os.path.join(a.out, "product.md"), "w", encoding="utf-8") as f:
        f.write(table(records, sims))
    print(os.path.join(a.out, "product.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
