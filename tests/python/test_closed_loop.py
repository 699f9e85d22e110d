"""Closed loops from Python: the controller and the LIPM simulator stepped in Python reproduce the
C++ scenario runner's log of the same scenario (same values, cycle by cycle); run_scenario on the
shipped scenario files, on dicts and on Scenario objects; the written run directory plots with
`python3 -m cpwalk.plot`. Run by ctest (python_closed_loop).
"""

import csv
import glob
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import cpwalk

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCENARIOS = sorted(glob.glob(os.path.join(REPO, "scenarios", "*.yaml")))
# Wall-clock columns: they differ between any two runs.
TIMING = {"cycle_us", "orientation_us", "translation_us"}


def python_loop(sc):
    """scenario_runner.cpp's loop, written with the bindings (without the interaction
    compensator and admittance, which are off in the scenarios used here)."""
    ctrl = cpwalk.WalkingController(sc.controller, sc.robot)
    sim = cpwalk.LipmSimulator(sc.robot, sc.lipm)
    pushes, forces = sc.pushes, sc.forces

    def force(t):
        f = np.zeros(2)
        for p in pushes:
            if p.duration > 0 and p.t <= t < p.t + p.duration:
                f += p.impulse[:2] / p.duration
        for e in forces:
            if e.t <= t < e.t + e.duration:
                f += e.force[:2]
        return f

    sim.set_external_force(force)
    for p in pushes:
        if p.duration == 0.0:
            sim.add_impulse(p.t, p.impulse[:2])
    T = sc.controller.sampling_time
    rows = []
    for k in range(int(np.floor(sc.duration / T + 1e-9))):
        t = k * T
        state = sim.measure()
        state.time = t
        cmd = sc.command_at(t)
        state.walk = t >= sc.start_stepping - 1e-12
        before = sim.state
        out = ctrl.step(state, cpwalk.VelocityCommand(cmd.vx, cmd.vy, cmd.wz))
        sim.advance(out, T)
        after = sim.state
        rows.append({
            "t": t, "cmd_vx": cmd.vx, "cmd_vy": cmd.vy, "cmd_wz": cmd.wz,
            "com_x": before.com[0], "com_y": before.com[1], "cp_x": before.cp[0],
            "cp_y": before.cp[1], "zmp_ref_x": out.zmp_ref[0], "zmp_ref_y": out.zmp_ref[1],
            "zmp_x": after.zmp[0], "zmp_y": after.zmp[1], "yaw": before.yaw,
            "yaw_rate": before.yaw_rate, "support": int(out.support),
            "lfoot_x": before.left_foot.x, "lfoot_y": before.left_foot.y,
            "lfoot_yaw": before.left_foot.yaw, "rfoot_x": before.right_foot.x,
            "rfoot_y": before.right_foot.y, "rfoot_yaw": before.right_foot.yaw,
            "next_x": out.landing.x, "next_y": out.landing.y, "next_yaw": out.landing.yaw,
            "fallen": float(after.fallen), "status": int(out.status), "mode": int(out.mode),
            "phase": out.phase, "step": out.step_index, "sat_vx": out.command.vx,
            "saturated": float(out.command_saturated), "com_ref_x": out.com_ref[0],
            "cp_ref_y": out.cp_ref[1], "yaw_ref": out.yaw_ref, "swing_x": out.swing.position[0],
            "swing_z": out.swing.position[2], "swing_yaw": out.swing.yaw,
            "qp_iterations": out.translation_iterations,
            "active_constraints": out.active_constraints,
            "cp_error": out.cp_error, "push_recovery": float(out.push_recovery),
            "step_extended": out.extended_cycles, "step_time_left": out.step_time_left,
        })
        if after.fallen:
            break
    return {key: np.array([r[key] for r in rows]) for key in rows[0]}


@pytest.mark.parametrize("name", ["table1", "push_forward", "push_left", "stop_and_go"])
def test_python_loop_matches_cpp_runner(name):
    path = os.path.join(REPO, "scenarios", name + ".yaml")
    sc = cpwalk.Scenario.load(path)
    # This loop runs every cycle for T: so does the runner without the re-plans inside a cycle
    # after a push (controller.push_check_interval, docs/formulation.md).
    sc.controller.push_check_interval = 0.0
    mine = python_loop(sc)
    log = cpwalk.run_scenario(sc)
    assert len(mine["t"]) == len(log["t"]) > 100
    for key, values in mine.items():
        np.testing.assert_array_equal(values, log[key], err_msg=f"{name}: column {key}")
    assert log["summary"]["fallen"] is False


def test_python_loop_matches_with_instantaneous_push_force_and_noise():
    sc = cpwalk.Scenario.from_dict({
        "name": "mixed",
        "duration": 6.0,
        "start_stepping": 0.4,
        "commands": [{"t": 0.0, "vx": 0.05}, {"t": 3.0, "vx": 0.1, "wz": 0.1}],
        "pushes": [{"t": 2.21, "impulse": [0.0, 2.0, 0.0], "duration": 0.0}],
        "forces": [{"t": 4.0, "duration": 0.5, "force": [5.0, -3.0, 0.0]}],
        "lipm": {"noise_com_position": 0.0005, "delay_cycles": 1, "seed": 11},
    })
    mine = python_loop(sc)
    log = cpwalk.run_scenario(sc)
    for key, values in mine.items():
        np.testing.assert_array_equal(values, log[key], err_msg=f"column {key}")
    assert log["summary"]["pushes"] == [{"t": 2.21, "impulse": [0.0, 2.0, 0.0], "duration": 0.0}]


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: os.path.basename(p))
def test_run_shipped_scenarios(path):
    sc = cpwalk.Scenario.load(path)
    log = cpwalk.run_scenario(path, sim="lipm")
    summary = log.pop("summary")
    assert set(cpwalk.log_columns()) == set(log)
    # A row per controller cycle: every T, and after a push also the re-plans inside a cycle
    # (controller.push_check_interval), which end on the T grid again.
    n = int(np.floor(sc.duration / sc.controller.sampling_time + 1e-9))
    pushed = len(sc.pushes) > 0
    for name, column in log.items():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64
        assert column.shape[0] == n or (pushed and n < column.shape[0] < n + 20), name
        assert np.all(np.isfinite(column)), name
    dt = np.diff(log["t"])
    if pushed:
        assert np.all(dt > 0) and np.all(dt <= sc.controller.sampling_time + 1e-12)
    else:
        np.testing.assert_allclose(dt, sc.controller.sampling_time)
    assert summary["scenario"] == sc.name and summary["sim"] == "lipm"
    assert summary["duration_s"] == pytest.approx(sc.duration)
    assert not summary["fallen"] and summary["fall_time"] is None
    assert 0 < summary["steps"] <= log["step"][-1]  # touch-downs <= steps started
    assert summary["cycle_us"]["median"] <= summary["cycle_us"]["p99"] <= summary["cycle_us"]["max"]


def test_run_dict_scenario_object_and_file_agree(tmp_path):
    d = {
        "name": "walk",
        "duration": 6.0,
        "commands": [{"t": 0.0, "vx": 0.1}],
        "controller": {"weights": {"cp_tracking": 1.6}},
    }
    from_dict = cpwalk.run_scenario(d)
    sc = cpwalk.Scenario.from_dict(d)
    sc.save(str(tmp_path / "walk.yaml"))
    from_file = cpwalk.run_scenario(tmp_path / "walk.yaml")  # os.PathLike
    from_object = cpwalk.run_scenario(sc)
    for other in (from_file, from_object):
        for key in cpwalk.log_columns():
            if key not in TIMING:
                np.testing.assert_array_equal(from_dict[key], other[key], err_msg=key)
    # It walks forward at about the commanded speed over the last 2 strides.
    t, x = from_dict["t"], from_dict["com_x"]
    late = t >= t[-1] - 2.56
    speed = (x[late][-1] - x[late][0]) / (t[late][-1] - t[late][0])
    assert 0.07 < speed < 0.13
    assert from_dict["summary"]["steps"] > 5


def test_run_errors():
    with pytest.raises(cpwalk.ConfigError, match="<dict>: duration = -1"):
        cpwalk.run_scenario({"duration": -1.0})
    with pytest.raises(cpwalk.ConfigError, match=r"<dict>: controller.weights.cp_tracking = 'a'"):
        cpwalk.run_scenario({"controller": {"weights": {"cp_tracking": "a"}}})
    with pytest.raises(cpwalk.ConfigError, match="<dict>: controller.step_duration"):
        cpwalk.run_scenario({"controller": {"step_duration": 0.5}})
    with pytest.raises(cpwalk.ConfigError, match="durration: unknown key"):
        cpwalk.run_scenario({"durration": 1.0})
    with pytest.raises(cpwalk.ConfigError, match="missing.yaml: cannot open the file"):
        cpwalk.run_scenario("missing.yaml")
    with pytest.raises(cpwalk.ConfigError, match='sim = "gazebo"'):
        cpwalk.run_scenario({"duration": 1.0}, sim="gazebo")
    with pytest.raises(TypeError, match="scenario: expected a path"):
        cpwalk.run_scenario(3)


def test_mujoco_runs_or_raises_clearly():
    d = {"name": "stand_mujoco", "duration": 1.0}
    if not cpwalk.HAVE_MUJOCO:
        with pytest.raises(RuntimeError, match="without the MuJoCo adapter"):
            cpwalk.run_scenario(d, sim="mujoco")
        return
    log = cpwalk.run_scenario(d, sim="mujoco")
    summary = log["summary"]
    assert summary["sim"] == "mujoco" and summary["scenario"] == "stand_mujoco"
    assert not summary["fallen"]
    assert set(cpwalk.log_columns()) <= set(log)
    assert len(log["t"]) == 25


def test_out_dir_matches_summary_and_plots(tmp_path):
    out = tmp_path / "run"
    log = cpwalk.run_scenario(os.path.join(REPO, "scenarios", "push_forward.yaml"), out=str(out))
    with open(out / "summary.json") as f:
        written = json.load(f)
    assert set(written) == set(log["summary"])
    for key in ("scenario", "sim", "fallen", "steps", "fallback_cycles", "pushes"):
        assert written[key] == log["summary"][key], key
    with open(out / "log.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(log["t"])
    np.testing.assert_allclose([float(r["com_x"]) for r in rows], log["com_x"], rtol=1e-8, atol=1e-9)
    # The figures from the same directory, through the package (python3 -m cpwalk.plot DIR).
    r = subprocess.run([sys.executable, "-m", "cpwalk.plot", str(out), "--format", "svg"],
                       capture_output=True, text=True, env=os.environ.copy(), timeout=300)
    assert r.returncode == 0, r.stderr
    for fig in ("cp_com_zmp", "footprints", "velocity", "timing"):
        assert (out / f"{fig}.svg").stat().st_size > 1000


def test_columns_and_summary_keys_come_from_one_definition(tmp_path):
    import importlib
    columns = importlib.import_module("cpwalk.columns")  # generated: cpwalk columns --python
    table = cpwalk.log_column_table()
    assert [tuple(r) for r in table] == [tuple(c) for c in columns.COLUMNS]
    assert tuple(cpwalk.log_columns()) == columns.COMMON
    keys = [k for k, _ in cpwalk.summary_keys()]
    log = cpwalk.run_scenario({"name": "keys", "duration": 0.4}, out=str(tmp_path / "run"))
    assert list(log["summary"]) == keys
    assert list(log)[:-1] == list(columns.COMMON)
    with open(tmp_path / "run" / "summary.json") as f:
        on_disk = json.load(f)
    assert on_disk == log["summary"]  # the file and the dict: the same definition and values
