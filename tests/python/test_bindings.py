"""Binding round-trips: settings fields (generic over every field of every settings class), repr,
YAML save/load, dict and pickle round-trips, errors naming the field, the controller's and the
simulator's input checks. Run by ctest (python_bindings) with PYTHONPATH=<build>/python.
"""

import copy
import math
import os
import pickle

import numpy as np
import pytest

import cpwalk

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

SETTINGS_CLASSES = [
    cpwalk.MpcWeights,
    cpwalk.StepBounds,
    cpwalk.VelocityLimits,
    cpwalk.QpSettings,
    cpwalk.WalkingControllerSettings,
    cpwalk.RobotDescription,
    cpwalk.LipmSimSettings,
    cpwalk.MujocoSimSettings,
    cpwalk.CommandSegment,
    cpwalk.Push,
    cpwalk.ExternalForce,
    cpwalk.Scenario,
]
YAML_CLASSES = [
    cpwalk.WalkingControllerSettings,
    cpwalk.RobotDescription,
    cpwalk.LipmSimSettings,
    cpwalk.QpSettings,
    cpwalk.Scenario,
]


def perturbed(value):
    """A different value of the same Python type (None for nested settings objects)."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 3
    if isinstance(value, float):
        return value * 1.5 + 0.25
    if isinstance(value, str):
        return value + "_x"
    if isinstance(value, np.ndarray):
        return value + 0.5
    if isinstance(value, list):
        return None
    return None


def leaf_fields(obj):
    """(name, value) of the fields of obj that are not nested settings or lists."""
    out = []
    for name in type(obj).fields:
        v = getattr(obj, name)
        if perturbed(v) is not None:
            out.append((name, v))
    return out


def perturbed_field(obj, name, value):
    """perturbed(value), or for a choice field (cls.choices) the next allowed name."""
    names = type(obj).choices.get(name)
    if names is None:
        return perturbed(value)
    return names[(names.index(value) + 1) % len(names)]


@pytest.mark.parametrize("cls", SETTINGS_CLASSES, ids=lambda c: c.__name__)
def test_every_field_set_get_repr_dict_pickle(cls):
    obj = cls()
    assert obj == cls()
    assert cls.fields, "visit_fields exposes the fields"
    assert set(obj.to_dict()) == set(cls.fields)
    for name, value in leaf_fields(obj):
        new = perturbed_field(obj, name, value)
        setattr(obj, name, new)
        got = getattr(obj, name)
        if isinstance(new, np.ndarray):
            np.testing.assert_array_equal(got, new)
            assert obj.to_dict()[name] == new.tolist()
        else:
            assert got == new and type(got) is type(new)
            assert obj.to_dict()[name] == new
        assert f"{name}={new.tolist() if isinstance(new, np.ndarray) else new!r}" in repr(obj)
    assert repr(obj).startswith(cls.__name__ + "(")
    assert obj != cls() or not leaf_fields(obj)
    assert cls.from_dict(obj.to_dict()) == obj
    assert cls(**obj.to_dict()) == obj
    assert pickle.loads(pickle.dumps(obj)) == obj
    assert copy.deepcopy(obj) == obj and copy.copy(obj) is not obj


@pytest.mark.parametrize("cls", SETTINGS_CLASSES, ids=lambda c: c.__name__)
def test_wrong_types_raise_type_error_naming_the_field(cls):
    obj = cls()
    for name, value in leaf_fields(obj):
        bad = 1.5 if isinstance(value, str) else "not a number"
        with pytest.raises((TypeError, ValueError), match=f"{cls.__name__}.{name}"):
            setattr(obj, name, bad)
        with pytest.raises(cpwalk.ConfigError, match=name):
            cls.from_dict({name: bad})
    with pytest.raises(TypeError, match="no_such_field"):
        cls(no_such_field=1)
    with pytest.raises(cpwalk.ConfigError, match="no_such_field: unknown key"):
        cls.from_dict({"no_such_field": 1})


def test_choice_fields_take_only_their_names():
    s = cpwalk.MujocoSimSettings()
    assert cpwalk.MujocoSimSettings.choices["integrator"] == ("model", "implicit", "Euler")
    assert s.integrator == "model"
    s.integrator = "Euler"
    assert s.integrator == "Euler" and s.to_dict()["integrator"] == "Euler"
    expected = "integrator = 'RK4': expected one of model, implicit or Euler"
    with pytest.raises(TypeError, match=expected):
        s.integrator = "RK4"
    with pytest.raises(cpwalk.ConfigError, match="integrator"):
        cpwalk.MujocoSimSettings.from_dict({"integrator": "euler"})
    assert cpwalk.WalkingControllerSettings.choices == {}


def test_numbers_are_type_checked():
    s = cpwalk.WalkingControllerSettings()
    s.sampling_time = 1  # an int is a number
    assert s.sampling_time == 1.0 and isinstance(s.sampling_time, float)
    s.sampling_time = np.float32(0.04)
    with pytest.raises(TypeError, match="steps_in_horizon"):
        s.steps_in_horizon = 4.0  # not an integer
    s.steps_in_horizon = np.int64(5)
    assert s.steps_in_horizon == 5
    with pytest.raises(TypeError, match="warm_start"):
        s.qp.warm_start = 1
    with pytest.raises(TypeError, match="sampling_time"):
        s.sampling_time = True
    lipm = cpwalk.LipmSimSettings(seed=2**64 - 1)
    assert lipm.seed == 2**64 - 1
    with pytest.raises(TypeError, match="seed"):
        lipm.seed = -1


def test_nested_settings_are_views_and_dicts_override_named_keys():
    s = cpwalk.WalkingControllerSettings()
    s.weights.cp_tracking = 2.5
    s.qp.max_iterations = 77
    assert s.weights.cp_tracking == 2.5 and s.qp.max_iterations == 77
    w = s.weights
    del s
    assert w.cp_tracking == 2.5  # the view keeps its owner alive
    s = cpwalk.WalkingControllerSettings(weights={"zmp_variation": 0.3})
    assert s.weights.zmp_variation == 0.3 and s.weights.cp_tracking == 1.5
    s.step_bounds = cpwalk.StepBounds(max_forward=0.1)
    assert s.step_bounds == cpwalk.StepBounds(max_forward=0.1)
    s.step_bounds = {"max_backward": 0.05}
    assert s.step_bounds.max_forward == 0.1 and s.step_bounds.max_backward == 0.05


def test_arrays_are_read_only_copies_with_checked_shapes():
    r = cpwalk.RobotDescription()
    poly = r.sole_polygon
    assert poly.shape == (4, 2)
    with pytest.raises(ValueError):
        poly[0, 0] = 1.0  # a copy: writing into it would be lost, so it is read-only
    r.sole_polygon = [[0.1, -0.04], [0.1, 0.04], [-0.1, 0.04], [-0.1, -0.04]]
    assert r.sole_polygon[0, 0] == 0.1
    with pytest.raises(ValueError, match=r"RobotDescription.sole_polygon: .*shape \(1, 3\)"):
        r.sole_polygon = [[1, 2, 3]]
    p = cpwalk.Push(impulse=(1, 2, 3))
    np.testing.assert_array_equal(p.impulse, [1, 2, 3])
    with pytest.raises(ValueError, match=r"Push.impulse: .*3 numbers"):
        p.impulse = [1, 2]


def test_lists_of_settings():
    sc = cpwalk.Scenario(
        commands=[{"t": 0.0, "vx": 0.1}, cpwalk.CommandSegment(t=2.0, wz=0.1)],
        pushes=[{"t": 1.0, "impulse": [3, 0, 0], "duration": 0.05}],
    )
    assert [c.t for c in sc.commands] == [0.0, 2.0]
    assert sc.commands[0].vy == 0.0  # list elements start from their defaults
    assert sc.command_at(2.5) == cpwalk.CommandSegment(t=2.0, wz=0.1)
    with pytest.raises(cpwalk.ConfigError, match=r"commands\[1\].vx = 'a': expected a number"):
        cpwalk.Scenario.from_dict({"commands": [{"t": 0}, {"vx": "a"}]})
    with pytest.raises(TypeError, match="commands"):
        sc.commands = 3


@pytest.mark.parametrize("cls", YAML_CLASSES, ids=lambda c: c.__name__)
def test_yaml_round_trip(cls, tmp_path):
    changes = {
        cpwalk.WalkingControllerSettings: dict(
            steps_in_horizon=5,
            cop_margin=0.0041,
            weights={"cp_tracking": 2.25, "yaw_jerk": 3e-6},
            step_bounds={"max_forward": 0.145},
            qp={"max_iterations": 123, "warm_start": False},
        ),
        cpwalk.RobotDescription: dict(
            name="other", mass=41.7, sole_polygon=[[0.1, -0.05], [0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05]]
        ),
        cpwalk.LipmSimSettings: dict(seed=2**40 + 7, noise_zmp=0.001, delay_cycles=2),
        cpwalk.QpSettings: dict(max_iterations=42, time_limit=0.01, feasibility_tolerance=1e-8),
        cpwalk.Scenario: dict(
            name="round trip",
            duration=3.3,
            commands=[{"t": 0.0, "vx": 0.1}, {"t": 1.0, "vy": 0.01}],
            pushes=[{"t": 1.5, "impulse": [2.0, 1.0, 0.0], "duration": 0.1}],
            forces=[{"t": 0.5, "duration": 1.0, "force": [1.0, 0.0, 0.0]}],
            controller={"weights": {"com_velocity": 0.7}},
            lipm={"mass_scale": 1.1},
        ),
    }[cls]
    obj = cls(**changes)
    obj.validate()
    assert obj != cls()
    path = tmp_path / "settings.yaml"
    obj.save(str(path))
    back = cls.load(str(path))
    assert back == obj
    assert repr(back) == repr(obj)
    assert cls.from_yaml(obj.to_yaml()) == obj


def test_shipped_scenarios_load():
    for name in ("table1", "push_forward", "walk_forward"):
        sc = cpwalk.Scenario.load(os.path.join(REPO, "scenarios", name + ".yaml"))
        assert sc.name == name
        assert sc == cpwalk.load_scenario(os.path.join(REPO, "scenarios", name + ".yaml"))
        assert cpwalk.Scenario.from_yaml(sc.to_yaml()) == sc


def test_bad_settings_raise_naming_the_field(tmp_path):
    assert issubclass(cpwalk.ConfigError, ValueError)
    with pytest.raises(cpwalk.ConfigError, match="step_duration = 0.5: expected a whole multiple"):
        cpwalk.WalkingController(cpwalk.WalkingControllerSettings(step_duration=0.5))
    with pytest.raises(cpwalk.ConfigError, match="steps_in_horizon"):
        cpwalk.WalkingControllerSettings(steps_in_horizon=2).validate()
    with pytest.raises(cpwalk.ConfigError, match="qp.max_iterations"):
        cpwalk.WalkingController(cpwalk.WalkingControllerSettings(qp={"max_iterations": -1}))
    with pytest.raises(cpwalk.ConfigError, match="mass"):
        cpwalk.WalkingController(robot=cpwalk.RobotDescription(mass=-1.0))
    with pytest.raises(cpwalk.ConfigError, match="time_step"):
        cpwalk.LipmSimulator(settings=cpwalk.LipmSimSettings(time_step=0.0))
    with pytest.raises(cpwalk.ConfigError, match="max_iterations = -1"):
        cpwalk.QpSettings(max_iterations=-1).validate()
    with pytest.raises(ValueError, match="duration = nan"):
        cpwalk.Scenario(duration=math.nan).validate()
    path = tmp_path / "bad.yaml"
    path.write_text("weights:\n  cp_trackin: 1.0\n")
    with pytest.raises(cpwalk.ConfigError, match=r"bad.yaml:2:3: weights.cp_trackin: unknown key"):
        cpwalk.WalkingControllerSettings.load(str(path))
    path.write_text("sampling_time: .nan\n")
    with pytest.raises(cpwalk.ConfigError, match="bad.yaml: sampling_time = nan"):
        cpwalk.WalkingControllerSettings.load(str(path))
    with pytest.raises(cpwalk.ConfigError, match="cannot open the file"):
        cpwalk.Scenario.load(str(tmp_path / "missing.yaml"))
    with pytest.raises(cpwalk.ConfigError, match="cannot open the file for writing"):
        cpwalk.QpSettings().save(str(tmp_path / "no_dir" / "x.yaml"))


# ---------------------------------------------------------------- controller and simulator


def test_pose_command_and_input():
    p = cpwalk.Pose2(1.0, 2.0, 0.5)
    assert (p.x, p.y, p.yaw) == (1.0, 2.0, 0.5) and p == cpwalk.Pose2((1.0, 2.0, 0.5))
    np.testing.assert_array_equal(p.to_numpy(), [1.0, 2.0, 0.5])
    assert pickle.loads(pickle.dumps(p)) == p
    st = cpwalk.ControllerInput(time=0.5, com=[0.0, 0.0, 0.53], left_foot=(0.0, 0.075, 0.0))
    assert st.time == 0.5 and st.left_foot == cpwalk.Pose2(0.0, 0.075, 0.0)
    st.com[0] = 0.01  # a view
    assert st.com[0] == 0.01
    st.right_foot.y = -0.075
    assert st.right_foot.y == -0.075
    st.command = [0.1, 0.0, 0.0]
    assert st.command == cpwalk.VelocityCommand(0.1)
    with pytest.raises(ValueError, match=r"ControllerInput.com_velocity: .*2 numbers"):
        st.com_velocity = [1.0, 2.0, 3.0]
    with pytest.raises(TypeError, match="unexpected keyword argument 'foo'"):
        cpwalk.ControllerInput(foo=1)
    assert "ControllerInput(time=0.5" in repr(st)


def test_step_checks_input_and_returns_copies():
    settings = cpwalk.WalkingControllerSettings()
    ctrl = cpwalk.WalkingController(settings)
    sim = cpwalk.LipmSimulator()
    st = sim.measure()
    out0 = ctrl.step(st, cpwalk.VelocityCommand(vx=0.1))
    assert out0.status == cpwalk.CycleStatus.ok
    assert out0.zmp_ref.shape == (2,) and out0.com_ref.shape == (3,)
    assert out0.translation_status == "optimal" and out0.orientation_status == "optimal"
    sim.advance(out0, settings.sampling_time)
    st = sim.measure()
    st.time = settings.sampling_time
    out1 = ctrl.step(st, np.array([0.1, 0.0, 0.0]))
    assert out0.phase != out1.phase  # out0 is a copy, not a view of the controller's output
    assert ctrl.output.phase == out1.phase
    for field, index in (("com", 1), ("com_velocity", 0)):
        bad = sim.measure()
        getattr(bad, field)[index] = math.nan
        with pytest.raises(ValueError, match=rf"state.{field}\[{index}\] = nan"):
            ctrl.step(bad)
    bad = sim.measure()
    bad.left_foot.yaw = math.inf
    with pytest.raises(ValueError, match="state.left_foot.yaw = inf"):
        ctrl.step(bad)
    with pytest.raises(ValueError, match="command.wz = nan"):
        ctrl.step(sim.measure(), [0.0, 0.0, math.nan])
    with pytest.raises(ValueError, match=r"command: expected a 1-D array of 3 numbers, got shape \(2,\)"):
        ctrl.step(sim.measure(), [0.0, 0.0])
    # Unchecked, the C++ controller handles it: a status, never an exception or NaN.
    bad = sim.measure()
    bad.com[0] = math.nan
    out = ctrl.step(bad, validate=False)
    assert out.status == cpwalk.CycleStatus.invalid_input
    assert np.all(np.isfinite(out.zmp_ref))


def test_simulator_inputs():
    sim = cpwalk.LipmSimulator(cpwalk.RobotDescription(), cpwalk.LipmSimSettings())
    ctrl = cpwalk.WalkingController()
    out = ctrl.step(sim.measure())
    with pytest.raises(ValueError, match="period = 0.0"):
        sim.advance(out, 0.0)
    with pytest.raises(ValueError, match=r"impulse: .*2 numbers"):
        sim.add_impulse(1.0, [1.0, 2.0, 3.0])
    with pytest.raises(TypeError, match="callable"):
        sim.set_external_force(3)
    sim.set_external_force(lambda t: (1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="external force callback result"):
        sim.advance(out, 0.04)

    def boom(t):
        raise RuntimeError("from the callback")

    sim.reset()
    sim.set_external_force(boom)
    with pytest.raises(RuntimeError, match="from the callback"):
        sim.advance(out, 0.04)
    sim.set_external_force(None)
    sim.reset()
    sim.advance(out, 0.04)
    assert sim.state.time == pytest.approx(0.04)
    poly = sim.support_polygon()
    assert poly.ndim == 2 and poly.shape[1] == 2 and poly.shape[0] >= 4
    assert sim.actual_omega() == pytest.approx(cpwalk.RobotDescription().omega())


def test_external_force_moves_the_com():
    """A constant force on the CoM, through the Python callback, shifts the CoM its way."""

    def run(force):
        sim = cpwalk.LipmSimulator()
        ctrl = cpwalk.WalkingController()
        if force is not None:
            sim.set_external_force(lambda t: force)
        for k in range(10):
            st = sim.measure()
            st.time = k * 0.04
            st.walk = False
            sim.advance(ctrl.step(st), 0.04)
        return sim.state.com[0]

    assert run((20.0, 0.0)) > run(None) + 1e-4


def test_swing_trajectory_and_output_fields():
    settings = cpwalk.WalkingControllerSettings()
    ctrl = cpwalk.WalkingController(settings)
    sim = cpwalk.LipmSimulator()
    out = None
    for k in range(30):  # into single support
        st = sim.measure()
        st.time = k * settings.sampling_time
        out = ctrl.step(st, [0.1, 0.0, 0.0])
        sim.advance(out, settings.sampling_time)
    assert out.mode == cpwalk.GaitMode.stepping and out.support in (cpwalk.Support.left, cpwalk.Support.right)
    traj = out.swing_trajectory
    assert traj.t_start < traj.t_end
    mid = traj.evaluate(0.5 * (traj.t_start + traj.t_end))
    assert mid.position.shape == (3,) and mid.position[2] > 0.0  # the swing foot is in the air
    end = traj.evaluate(traj.t_end)
    assert end.position[2] == pytest.approx(0.0, abs=1e-12)
    assert end.position[0] == pytest.approx(traj.landing.x)


def test_package_without_the_extension_still_plots(tmp_path):
    """The source tree's package (no compiled extension): cpwalk.plot works, the rest says why."""
    import subprocess
    import sys

    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "python"), PYTHONDONTWRITEBYTECODE="1")
    code = (
        "import cpwalk, cpwalk.plot\n"
        "try:\n"
        "    cpwalk.WalkingController\n"
        "except ImportError as e:\n"
        "    print('ImportError', e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "ImportError cpwalk.WalkingController: the compiled bindings" in r.stdout
