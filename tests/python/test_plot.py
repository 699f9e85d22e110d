#!/usr/bin/python3
"""Checks for python/cpwalk/plot.py (plain script, no pytest).

Synthesises realistic run directories (LIPM-like lateral sway, feet alternating at ±0.075 m and
advancing 0.04 m per 0.64 s step along a gentle left turn, two pushes), runs plot.py as a
subprocess with /usr/bin/python3 and checks the outputs and the error handling.
Exit status 0 when every check passes; the last line is "N passed, M failed".

Set CPWALK_KEEP_PLOTS=DIR to keep the generated run directories and figures in DIR.
"""

import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PLOT = os.path.join(REPO, "python", "cpwalk", "plot.py")
PYTHON = "/usr/bin/python3"



def _generated_columns():
    """The required columns from the generated table (python/cpwalk/columns.py)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "_log_columns", os.path.join(REPO, "python", "cpwalk", "columns.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return list(module.REQUIRED)


COLUMNS = _generated_columns()
FIGURES = ("cp_com_zmp", "footprints", "velocity", "timing")
SOLE = [[0.11, 0.045], [-0.09, 0.045], [-0.09, -0.045], [0.11, -0.045]]

passed = 0
failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print(f"PASS {name}")
    else:
        failed += 1
        print(f"FAIL {name}" + (f": {detail}" if detail else ""))
    return cond


# --------------------------------------------------------------------------------------------
# Synthetic run
# --------------------------------------------------------------------------------------------

def synth_rows(n_steps=14, dt=0.04, tsp=0.64, step_len=0.04, half_width=0.075, wz=0.05,
               pushes=(), feedback=False, fall_at=None, extra=True):
    """A LIPM-like walk: initial double support of one step duration, then alternating single
    support (left first), the swing foot landing `step_len` further along an arc of curvature
    wz/v. The CoM follows the arc and sways towards the stance foot."""
    v = step_len / tsp
    kappa = wz / v
    g, zc = 9.81, 0.8
    omega = math.sqrt(g / zc)
    amp = 0.035

    def path(s):
        psi = kappa * s
        if abs(kappa) < 1e-12:
            return s, 0.0, 0.0
        return math.sin(psi) / kappa, (1.0 - math.cos(psi)) / kappa, psi

    def foot_at(s, d):
        x, y, psi = path(s)
        return (x - d * math.sin(psi), y + d * math.cos(psi), psi)

    t0 = tsp  # initial double support
    n = int(round((t0 + n_steps * tsp) / dt)) + 1
    left = foot_at(0.0, half_width)
    right = foot_at(0.0, -half_width)
    rows = []
    state = []
    for i in range(n):
        t = i * dt
        if t < t0 - 1e-9:
            k, sup, tau = -1, 2, 0.0
        else:
            k = min(int((t - t0 + 1e-9) // tsp), n_steps - 1)
            tau = t - t0 - k * tsp
            sup = 0 if k % 2 == 0 else 1
            # Land the previous swing foot at the start of step k.
            if k >= 1:
                s_land = k * step_len
                if (k - 1) % 2 == 0:  # step k-1 had left support: right foot swung
                    right = foot_at(s_land, -half_width)
                else:
                    left = foot_at(s_land, half_width)
        s_com = max(0.0, v * (t - t0)) if t >= t0 else 0.0
        px, py, psi = path(s_com)
        if sup == 2:
            lat = 0.0
        else:
            lat = (amp if sup == 0 else -amp) * math.sin(math.pi * tau / tsp)
        # Push response: lateral / sagittal bump decaying after each push.
        bump_x = bump_y = 0.0
        for p in pushes:
            if t >= p["t"]:
                e = (t - p["t"]) * math.exp(-(t - p["t"]) / 0.3) / 0.3
                bump_x += 0.004 * p["impulse"][0] * e
                bump_y += 0.004 * p["impulse"][1] * e
        cx = px - lat * math.sin(psi) + bump_x
        cy = py + lat * math.cos(psi) + bump_y
        # Planned landing of the swing foot (the plan converges during the step).
        if sup == 2:
            nxt = foot_at(step_len, -half_width)
        else:
            d = -half_width if sup == 0 else half_width
            nx, ny, nyaw = foot_at((k + 1) * step_len, d)
            err = 0.01 * (1.0 - tau / tsp)
            nxt = (nx + err, ny - err, nyaw)
        stance = left if sup == 0 else right if sup == 1 else (
            (left[0] + right[0]) / 2, (left[1] + right[1]) / 2, 0.0)
        state.append(dict(t=t, cx=cx, cy=cy, psi=psi, sup=sup, left=left, right=right, nxt=nxt,
                          zr=stance))
    # Velocities by finite differences, CP from the LIPM.
    for i, st in enumerate(state):
        a, b = state[max(i - 1, 0)], state[min(i + 1, n - 1)]
        h = b["t"] - a["t"]
        vx = (b["cx"] - a["cx"]) / h
        vy = (b["cy"] - a["cy"]) / h
        yaw_rate = (b["psi"] - a["psi"]) / h + 0.02 * math.cos(7.0 * st["t"])
        noise = 0.002 * math.sin(13.7 * st["t"] + 0.3)
        cyc = 310.0 + 40.0 * math.sin(2.3 * i) ** 2 + (900.0 if i % 97 == 13 else 0.0)
        fallen = 1 if (fall_at is not None and st["t"] >= fall_at) else 0
        row = dict(
            t=st["t"], cmd_vx=v if st["t"] >= t0 else 0.0, cmd_vy=0.0,
            cmd_wz=wz if st["t"] >= t0 else 0.0,
            com_x=st["cx"], com_y=st["cy"], com_z=zc, com_vx=vx, com_vy=vy,
            cp_x=st["cx"] + vx / omega, cp_y=st["cy"] + vy / omega,
            zmp_ref_x=st["zr"][0], zmp_ref_y=st["zr"][1],
            zmp_x=st["zr"][0] + noise, zmp_y=st["zr"][1] - noise,
            yaw=st["psi"] + 0.01 * math.sin(7.0 * st["t"]) / 7.0 * 2, yaw_rate=yaw_rate,
            support=st["sup"],
            lfoot_x=st["left"][0], lfoot_y=st["left"][1], lfoot_yaw=st["left"][2],
            rfoot_x=st["right"][0], rfoot_y=st["right"][1], rfoot_yaw=st["right"][2],
            next_x=st["nxt"][0], next_y=st["nxt"][1], next_yaw=st["nxt"][2],
            cycle_us=cyc, qp_status=0, fallen=fallen)
        if extra:
            row["pelvis_z"] = zc + 0.05
            row["note"] = "ok"  # non-numeric unknown column: must be ignored
        if feedback:
            row["fb_vx"] = 0.01 * math.sin(0.9 * st["t"])
            row["fb_vy"] = 0.02 * math.sin(2.0 * st["t"]) * math.exp(-0.1 * st["t"])
            row["fb_wz"] = 0.03 * math.cos(0.7 * st["t"])
        rows.append(row)
    return rows


def write_run(run_dir, rows=None, summary_extra=None, columns=None, **kw):
    os.makedirs(run_dir, exist_ok=True)
    pushes = kw.pop("pushes", [
        {"t": 3.1, "impulse": [0.0, 12.0, 0.0], "duration": 0.1},
        {"t": 6.0, "impulse": [-8.0, 3.0, 0.0], "duration": 0.1},
    ])
    if rows is None:
        rows = synth_rows(pushes=pushes, **kw)
    if columns is None:
        columns = list(COLUMNS) + [c for c in rows[0] if c not in COLUMNS]
    with open(os.path.join(run_dir, "log.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], str) else
                        (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in columns])
    cyc = sorted(r["cycle_us"] for r in rows)
    summary = {
        "scenario": "synthetic_turn", "sim": "lipm", "duration_s": rows[-1]["t"],
        "fallen": any(r["fallen"] for r in rows), "steps": 14, "sole_polygon": SOLE,
        "cycle_us": {"median": cyc[len(cyc) // 2],
                     "p99": cyc[min(len(cyc) - 1, int(0.99 * len(cyc)))], "max": cyc[-1]},
        "step_duration": 0.64, "pushes": pushes,
    }
    if summary_extra:
        summary.update(summary_extra)
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    return rows


def run_plot(*args):
    p = subprocess.run([PYTHON, PLOT] + list(args), capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def check_pngs(tag, out_dir, stdout):
    listed = [l for l in stdout.splitlines() if l.strip()]
    expected = [os.path.join(out_dir, f"{n}.png") for n in FIGURES]
    check(f"{tag}: stdout lists the four written paths", listed == expected,
          f"got {listed!r}")
    for path in expected:
        name = os.path.basename(path)
        if not check(f"{tag}: {name} exists", os.path.isfile(path)):
            continue
        size = os.path.getsize(path)
        dims = png_size(path)
        check(f"{tag}: {name} is a PNG", dims is not None)
        check(f"{tag}: {name} has a reasonable file size", 15_000 < size < 3_000_000,
              f"{size} bytes")
        if dims:
            check(f"{tag}: {name} has sensible dimensions", 800 <= dims[0] <= 2000 and
                  500 <= dims[1] <= 1500, f"{dims[0]}x{dims[1]}")


def expect_error(tag, run_dir, needles, *extra):
    rc, out, err = run_plot(run_dir, *extra)
    check(f"{tag}: exit code 2", rc == 2, f"rc={rc}, stderr={err.strip()!r}")
    check(f"{tag}: no traceback", "Traceback" not in err, err.strip()[-500:])
    for n in needles:
        check(f"{tag}: message mentions {n!r}", n in err, f"stderr={err.strip()!r}")
    return err


def modify_log(run_dir, fn):
    path = os.path.join(run_dir, "log.csv")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    rows = fn(rows)
    with open(path, "w", newline="") as f:
        csv.writer(f).writerows(rows)


# --------------------------------------------------------------------------------------------
# Checks
# --------------------------------------------------------------------------------------------

def test_unit(tmp):
    """In-process checks of the module's helpers (imported as cpwalk.plot)."""
    sys.path.insert(0, os.path.join(REPO, "python"))
    try:
        import numpy as np
        import cpwalk.plot as cp
    finally:
        sys.path.pop(0)
    run = os.path.join(tmp, "unit")
    write_run(run)
    log, summary = cp.load_run(run)
    check("unit: log parsed with all rows", len(log["t"]) == 241, str(len(log["t"])))
    check("unit: unknown columns ignored", "pelvis_z" not in log and "note" not in log)

    # Support bounds: the first row is double support, feet at (0, ±0.075), yaw 0.
    xlo, xhi, ylo, yhi = cp.support_bounds(log, summary["_sole_left"], summary["_sole_right"])
    check("unit: double-support bounds = hull of both soles",
          np.allclose([xlo[0], xhi[0], ylo[0], yhi[0]], [-0.09, 0.11, -0.12, 0.12], atol=1e-5),
          str([xlo[0], xhi[0], ylo[0], yhi[0]]))
    i = int(np.flatnonzero(log["support"] == 0)[0])
    check("unit: left-support bounds = left sole",
          np.allclose([ylo[i], yhi[i]], [0.03, 0.12], atol=1e-5), str([ylo[i], yhi[i]]))
    # Rotated sole: a 90° yaw swaps the x / y extents.
    fake = {k: np.array([v]) for k, v in dict(
        lfoot_x=1.0, lfoot_y=2.0, lfoot_yaw=math.pi / 2, rfoot_x=0.0, rfoot_y=0.0,
        rfoot_yaw=0.0).items()}
    fake["support"] = np.array([0])
    b = cp.support_bounds(fake, np.array(SOLE, float), np.array(SOLE, float))
    check("unit: support bounds rotate the sole by the foot yaw",
          np.allclose([v[0] for v in b], [1 - 0.045, 1 + 0.045, 2 - 0.09, 2 + 0.11], atol=1e-9),
          str([v[0] for v in b]))

    # Footprints: initial pose of each foot + 7 landings each (14 steps, the last one lands
    # the foot that swung in step 13 only after the log ends -> 13 landings in total).
    t = log["t"]
    sup = log["support"]
    nl = len(cp.landing_poses(t, log["lfoot_x"], log["lfoot_y"], log["lfoot_yaw"],
                              (sup == 0) | (sup == 2)))
    nr = len(cp.landing_poses(t, log["rfoot_x"], log["rfoot_y"], log["rfoot_yaw"],
                              (sup == 1) | (sup == 2)))
    check("unit: distinct footprints found", nl + nr == 2 + 13, f"left {nl}, right {nr}")

    # Stride-averaged velocity in the robot frame recovers the commanded 0.0625 m/s forward
    # (run without pushes, which would perturb the CoM).
    quiet_run = os.path.join(tmp, "unit-no-push")
    write_run(quiet_run, pushes=[])
    qlog, _ = cp.load_run(quiet_run)
    t = qlog["t"]
    valid, vx, vy, wz = cp.stride_averaged_velocity(t, qlog["com_x"], qlog["com_y"],
                                                    qlog["yaw"], 0.64)
    late = valid & (t > 2.6)
    check("unit: stride-averaged vx ~ command",
          np.allclose(vx[late], 0.0625, atol=0.004), f"{np.nanmin(vx[late]):.4f}.."
          f"{np.nanmax(vx[late]):.4f}")
    check("unit: stride-averaged vy ~ 0", np.allclose(vy[late], 0.0, atol=0.002),
          f"max |vy| {np.nanmax(abs(vy[late])):.4f}")
    check("unit: stride-averaged yaw rate ~ command", np.allclose(wz[late], 0.05, atol=0.01))
    check("unit: stride average undefined during the first 2·T_sp",
          not valid[t < 1.27].any() and valid[t > 1.29].all())

    # Error type for bad input when used as a library.
    try:
        cp.load_run(os.path.join(tmp, "does-not-exist"))
        ok = False
    except cp.LogError:
        ok = True
    check("unit: load_run raises LogError on a missing dir", ok)


def test_import_side_effects():
    code = ("import sys; sys.path.insert(0, %r); import cpwalk.plot as p; "
            "bad = [m for m in ('matplotlib.pyplot', 'matplotlib.backends.backend_agg') "
            "if m in sys.modules]; print('LOADED', bad); callable(p.main) or sys.exit(3)"
            % os.path.join(REPO, "python"))
    r = subprocess.run([PYTHON, "-c", code], capture_output=True, text=True, timeout=120)
    check("import: cpwalk.plot imports cleanly", r.returncode == 0, r.stderr.strip()[-500:])
    check("import: no pyplot / backend loaded at import", "LOADED []" in r.stdout,
          r.stdout.strip())


def test_success(tmp):
    run = os.path.join(tmp, "walk")
    write_run(run)
    rc, out, err = run_plot(run)
    check("png: exit code 0", rc == 0, err.strip()[-800:])
    check("png: nothing on stderr", err.strip() == "", err.strip()[-800:])
    check_pngs("png", run, out)

    out_dir = os.path.join(tmp, "svg-out", "nested")
    rc, out, err = run_plot(run, "--format", "svg", "--out", out_dir)
    check("svg: exit code 0", rc == 0, err.strip()[-800:])
    listed = [l for l in out.splitlines() if l.strip()]
    check("svg: stdout lists four .svg paths in OUTDIR",
          listed == [os.path.join(out_dir, f"{n}.svg") for n in FIGURES], repr(listed))
    for n in FIGURES:
        p = os.path.join(out_dir, f"{n}.svg")
        ok = os.path.isfile(p)
        if ok:
            with open(p, encoding="utf-8") as f:
                text = f.read()
            ok = "<svg" in text and text.rstrip().endswith("</svg>") and len(text) > 10_000
        check(f"svg: {n}.svg is a valid SVG", ok)
    check("svg: nothing written into RUN_DIR", not any(
        f.endswith(".svg") for f in os.listdir(run)))

    pdf_dir = os.path.join(tmp, "pdf-out")
    rc, out, err = run_plot(run, "--out", pdf_dir, "--format", "pdf")
    ok = rc == 0
    for n in FIGURES:
        p = os.path.join(pdf_dir, f"{n}.pdf")
        if not (os.path.isfile(p) and open(p, "rb").read(5) == b"%PDF-"):
            ok = False
    check("pdf: four PDFs written", ok, err.strip()[-800:])

    # Feedback columns, per-foot sole polygons, step_duration, a fall, no pushes.
    run2 = os.path.join(tmp, "walk-fb-fall")
    left = [[0.12, 0.05], [-0.08, 0.05], [-0.08, -0.035], [0.0, -0.045], [0.12, -0.035]]
    right = [[x, -y] for x, y in left]
    write_run(run2, feedback=True, fall_at=8.0, pushes=[],
              summary_extra={"sole_polygon_left": left, "sole_polygon_right": right,
                             "step_duration": 0.64, "pushes": []})
    rc, out, err = run_plot(run2)
    check("feedback+fall: exit code 0", rc == 0, err.strip()[-800:])
    check_pngs("feedback+fall", run2, out)
    v3 = png_size(os.path.join(run, "velocity.png"))
    v4 = png_size(os.path.join(run2, "velocity.png"))
    check("feedback+fall: velocity figure grows an extra panel",
          v3 is not None and v4 is not None and v4[1] > v3[1], f"{v3} vs {v4}")

    # Summary without the optional 'pushes' key; a one-row log.
    run3 = os.path.join(tmp, "one-row")
    rows = synth_rows()[:1]
    write_run(run3, rows=rows)
    with open(os.path.join(run3, "summary.json")) as f:
        s = json.load(f)
    del s["pushes"]
    with open(os.path.join(run3, "summary.json"), "w") as f:
        json.dump(s, f)
    rc, out, err = run_plot(run3)
    check("one-row log without pushes: exit code 0", rc == 0, err.strip()[-800:])
    check("one-row log: no traceback", "Traceback" not in err)


def test_errors(tmp):
    base = os.path.join(tmp, "good")
    write_run(base)

    def copy(name):
        d = os.path.join(tmp, name)
        shutil.copytree(base, d)
        return d

    missing = os.path.join(tmp, "no-such-run")
    expect_error("missing dir", missing, [missing, "does not exist"])

    d = copy("no-log")
    os.remove(os.path.join(d, "log.csv"))
    expect_error("missing log.csv", d, ["log.csv", "not found"])

    d = copy("missing-column")
    modify_log(d, lambda rows: [r[:5] + r[6:] for r in rows])  # drop com_y
    expect_error("missing column", d, ["log.csv", "com_y", "missing required column"])

    d = copy("non-numeric")

    def poison(rows):
        j = rows[0].index("zmp_x")
        rows[10][j] = "abc"  # data row 10 -> file line 11
        return rows
    modify_log(d, poison)
    expect_error("non-numeric cell", d, ["log.csv", "zmp_x", "'abc'", "line 11", "non-numeric"])

    d = copy("empty-cell")

    def blank(rows):
        rows[5][rows[0].index("support")] = ""
        return rows
    modify_log(d, blank)
    expect_error("empty cell", d, ["log.csv", "support", "line 6"])

    d = copy("header-only")
    modify_log(d, lambda rows: rows[:1])
    expect_error("header only", d, ["log.csv", "no data rows"])

    d = copy("empty-file")
    open(os.path.join(d, "log.csv"), "w").close()
    expect_error("empty log", d, ["log.csv", "empty"])

    d = copy("ragged")
    modify_log(d, lambda rows: rows[:20] + [rows[20][:-3]] + rows[21:])
    expect_error("ragged row", d, ["log.csv", "line 21", "fields"])

    d = copy("bad-support")

    def sup3(rows):
        rows[7][rows[0].index("support")] = "3"
        return rows
    modify_log(d, sup3)
    expect_error("bad support value", d, ["log.csv", "support"])

    d = copy("time-backwards")

    def back(rows):
        rows[30][0] = "0.1"
        return rows
    modify_log(d, back)
    expect_error("time going backwards", d, ["log.csv", "'t'", "backwards"])

    d = copy("no-summary")
    os.remove(os.path.join(d, "summary.json"))
    expect_error("missing summary.json", d, ["summary.json", "not found"])

    d = copy("bad-json")
    with open(os.path.join(d, "summary.json"), "w") as f:
        f.write('{"scenario": "x", ')
    expect_error("malformed summary.json", d, ["summary.json", "invalid JSON"])

    d = copy("no-sole")
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    del s["sole_polygon"]
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(s, f)
    expect_error("summary without sole_polygon", d, ["summary.json", "sole_polygon"])

    d = copy("bad-sole")
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    s["sole_polygon"] = [[0.1, 0.05], [0.1, "x"], [0, 0]]
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(s, f)
    expect_error("malformed sole_polygon", d, ["summary.json", "sole_polygon"])

    d = copy("bad-push")
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    s["pushes"] = [{"t": 1.0, "impulse": "big"}]
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(s, f)
    expect_error("malformed push", d, ["summary.json", "pushes", "impulse"])

    rc, out, err = run_plot(base, "--format", "bmp")
    check("bad --format: exit code 2", rc == 2, f"rc={rc}")
    check("bad --format: message names the option", "--format" in err, err.strip())


def main():
    if not os.path.isfile(PLOT):
        print(f"FAIL plot.py not found at {PLOT}")
        print("0 passed, 1 failed")
        return 1
    keep = os.environ.get("CPWALK_KEEP_PLOTS")
    if keep:
        tmp = os.path.abspath(keep)
        shutil.rmtree(tmp, ignore_errors=True)
        os.makedirs(tmp)
    else:
        tmp = tempfile.mkdtemp(prefix="cpwalk_test_plot_")
    try:
        for fn in (lambda: test_unit(tmp), test_import_side_effects, lambda: test_success(tmp),
                   lambda: test_errors(tmp)):
            try:
                fn()
            except Exception as e:  # a crash in a check group counts as one failure
                import traceback
                traceback.print_exc()
                check("check group ran without an exception", False, repr(e))
    finally:
        if not keep:
            shutil.rmtree(tmp, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
