#!/usr/bin/env python3
"""Writes h1_2_like.urdf (run: /usr/bin/python3 models/h1_2_like/generate.py).

A mesh-free URDF of a humanoid with the Unitree H1_2's kinematics, masses, inertias, joint
ranges and torque (effort) limits, written for cpwalk from the numbers published in Unitree's
description (README.md, "Source": unitreerobotics/unitree_ros,
robots/h1_2_description/h1_2_handless.urdf, commit c817a6ad9837d21a2c248cbca255771f92562c60,
BSD-3-Clause). Only numbers are carried over, into the tables below; the collision geometry is
this project's own (primitives, box soles), there are no visual meshes.

`cpwalk robot import models/h1_2_like/h1_2_like.urdf --config models/h1_2_like/import.yaml
--out DIR` makes it cpwalk's model (docs/porting.md). `generate.py --import build/apps/cli/cpwalk`
writes the URDF and runs that import, keeping its model as h1_2_like.xml with its robot.yaml
and controller.yaml (committed; tests/mujoco/test_robot_h1_2_like.cpp checks that a re-import
reproduces them).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

# ------------------------------------------------------------------ inertial table (source)
# link: mass (kg), CoM (m, link frame), inertia (ixx, ixy, ixz, iyy, iyz, izz; kg m^2) of the
# LEFT side; the right side mirrors y (ixy and iyz change sign, the CoM's y too).
INERTIAL = {
    "pelvis": (5.983, (-0.0004, 3.7e-05, -0.046864),
               (49168.411e-6, -19.869e-6, -48.460e-6, 9025.844e-6, 3.431e-6, 53155.891e-6)),
    "hip_yaw_link": (2.829, (0.0, -0.026197, 0.006647),
                     (4553.605e-6, 0.005e-6, 0.817e-6, 5688.730e-6, -345.157e-6, 3548.907e-6)),
    "hip_pitch_link": (2.920, (-0.00781, -0.004724, -0.000063),
                       (5594.7e-6, 143.308e-6, -11.847e-6, 3862.581e-6, -9.607e-6, 4450.563e-6)),
    "hip_roll_link": (4.962, (0.004171, -0.008576, -0.194509),
                      (46305.869e-6, -322.626e-6, -1199.703e-6, 47955.402e-6, 288.147e-6,
                       8914.518e-6)),
    "knee_link": (3.839, (0.000179, 0.000121, -0.168936),
                  (39002.363e-6, -72.364e-6, -794.506e-6, 39042.376e-6, -18.663e-6, 5029.829e-6)),
    "ankle_pitch_link": (0.102, (-0.000294, 0.0, -0.010794),
                         (23.944e-6, 0.0, 0.121e-6, 21.837e-6, 0.0, 13.414e-6)),
    "ankle_roll_link": (0.747, (0.029589, 0.0, -0.015973),
                        (648.830e-6, 0.0, 158.380e-6, 3435.339e-6, 0.0, 3583.259e-6)),
    "torso_link": (17.789, (0.000489, 0.002797, 0.20484),
                   (0.4873, -0.00053763, 0.0020276, 0.40963, -0.00074582, 0.12785)),
    "shoulder_pitch_link": (1.327, (0.003053, 0.06042, -0.0059),
                            (0.00058661, -2.0157e-05, 2.985e-06, 0.0003989, 2.238e-05,
                             0.00052936)),
    "shoulder_roll_link": (1.393, (-0.030932, -1e-06, -0.10609),
                           (0.0018408, 3.98e-07, -0.00048324, 0.001934638, 1.61e-07,
                            0.000617733)),
    "shoulder_yaw_link": (1.505, (0.004583, 0.001128, -0.001128),
                          (0.004199, -1.7786e-05, 0.00018372, 0.0043139, 9.278e-05, 0.00065755)),
    "elbow_link": (0.691, (0.077092, -0.028751, -0.009714),
                   (0.000318491, 0.000224554, 6.62076e-05, 0.000861224, -2.3329e-05,
                    0.000897899)),
    "wrist_roll_link": (0.683, (0.035281, -0.002320, 0.000337),
                        (0.000313275, 0.000016521, -0.000002501, 0.000310412, 0.000005435,
                         0.000345998)),
    "wrist_pitch_link": (0.484, (0.020395, 0.000036, -0.002973),
                         (0.000071364, 0.000000308, 0.000001485, 0.000069915, -0.000000088,
                          0.000070702)),
    "wrist_yaw_link": (0.124, (0.027967, 0.000096, 0.000739),
                       (137.3e-6, -0.171e-6, 2.942e-6, 169.998e-6, -0.025e-6, 84.808e-6)),
}

# ------------------------------------------------------------------ joint table (source)
# joint: parent, child, origin xyz (left side), origin roll (rad), axis, range (left side, rad),
# effort (N m). The right side mirrors y: origins' y, the roll of the origin and the ranges of
# the roll and yaw joints change sign (the axes are the same on both sides, as in the source).
LEG = [
    ("hip_yaw", "pelvis", "hip_yaw_link", (0, 0.0875, -0.1632), 0, "z", (-0.43, 0.43), 200),
    ("hip_pitch", "hip_yaw_link", "hip_pitch_link", (0, 0.0755, 0), 0, "y", (-3.14, 2.5), 200),
    ("hip_roll", "hip_pitch_link", "hip_roll_link", (0, 0, 0), 0, "x", (-0.43, 3.14), 200),
    ("knee", "hip_roll_link", "knee_link", (0, 0, -0.4), 0, "y", (-0.12, 2.19), 300),
    ("ankle_pitch", "knee_link", "ankle_pitch_link", (0, 0, -0.4), 0, "y", (-0.897334, 0.523598),
     60),
    ("ankle_roll", "ankle_pitch_link", "ankle_roll_link", (0, 0, -0.02), 0, "x",
     (-0.261799, 0.261799), 40),
]
ARM = [
    ("shoulder_pitch", "torso_link", "shoulder_pitch_link", (0, 0.14806, 0.42333), 0.2618, "y",
     (-3.14, 1.57), 40),
    ("shoulder_roll", "shoulder_pitch_link", "shoulder_roll_link", (0.0342, 0.061999, -0.0060011),
     -0.2618, "x", (-0.38, 3.4), 40),
    ("shoulder_yaw", "shoulder_roll_link", "shoulder_yaw_link", (-0.0342, 0, -0.1456), 0, "z",
     (-2.66, 3.01), 18),
    ("elbow", "shoulder_yaw_link", "elbow_link", (0.006, 0.0329, -0.182), 0, "y", (-0.95, 3.18),
     18),
    ("wrist_roll", "elbow_link", "wrist_roll_link", (0.121, -0.0329, -0.011), 0, "x",
     (-3.01, 2.75), 19),
    ("wrist_pitch", "wrist_roll_link", "wrist_pitch_link", (0.087, 0, 0), 0, "y",
     (-0.4625, 0.4625), 19),
    ("wrist_yaw", "wrist_pitch_link", "wrist_yaw_link", (0.020, 0, 0), 0, "z", (-1.27, 1.27), 19),
]
TORSO = ("torso", "pelvis", "torso_link", (0, 0, 0), 0, "z", (-2.35, 2.35), 200)
AXES = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}
# velocity limits (rad/s, source; not read by the import: MuJoCo has no actuator speed limit)
VELOCITY = dict(hip_yaw=23, hip_pitch=23, hip_roll=23, knee=14, ankle_pitch=9, ankle_roll=9,
                torso=23, shoulder_pitch=9, shoulder_roll=9, shoulder_yaw=20, elbow=20,
                wrist_roll=31.4, wrist_pitch=31.4, wrist_yaw=31.4)

# ------------------------------------------------------------------ collision (this project's)
# Primitives only. The sole: a box under each ankle roll link, 0.22 x 0.08 m (the uniform box
# with the source foot link's mass and principal inertias is 0.226 x 0.080 x 0.063 m, centred at
# its CoM 0.0296 m ahead of the ankle), its bottom 0.0468 m below the ankle roll axis (the
# source MJCF's pelvis height of 1.03 m at the zero pose minus the leg's joint offsets). It is
# not in the URDF: MuJoCo's URDF geoms have no names, so import.yaml adds it as `sole_box`.
SOLE = dict(size=(0.22, 0.08, 0.02), pos=(0.03, 0.0, -0.0368))
COLLISION = {  # link: [(type, size, xyz)], left side
    "pelvis": [("box", (0.12, 0.26, 0.12), (0, 0, -0.04))],
    "hip_roll_link": [("cylinder", (0.06, 0.22), (0, 0, -0.2))],
    "knee_link": [("cylinder", (0.04, 0.2), (0, 0, -0.2))],  # the source's own primitive
    "torso_link": [("box", (0.16, 0.30, 0.36), (0, 0, 0.26)), ("sphere", (0.1,), (0, 0, 0.65))],
    "shoulder_roll_link": [("cylinder", (0.04, 0.14), (-0.03, 0, -0.08))],
    "elbow_link": [("cylinder", (0.035, 0.1), (0.06, -0.03, 0))],
}


def f(*v):
    return " ".join(f"{x:.10g}" for x in v)


def mirror_inertial(name, side):
    m, c, (ixx, ixy, ixz, iyy, iyz, izz) = INERTIAL[name]
    if side == "right":
        c, ixy, iyz = (c[0], -c[1], c[2]), -ixy, -iyz
    return m, c, (ixx, ixy, ixz, iyy, iyz, izz)


def link(name, key, side):
    m, c, (ixx, ixy, ixz, iyy, iyz, izz) = mirror_inertial(key, side)
    s = -1 if side == "right" else 1
    geoms = ""
    for typ, size, xyz in COLLISION.get(key, []):
        if typ == "cylinder":
            g = f'<cylinder radius="{size[0]:g}" length="{size[1]:g}"/>'
        else:
            g = f'<box size="{f(*size)}"/>' if typ == "box" else f'<sphere radius="{size[0]:g}"/>'
        geoms += (f'\n    <collision><origin xyz="{f(xyz[0], s * xyz[1], xyz[2])}"/>'
                  f'<geometry>{g}</geometry></collision>')
    return (f'  <link name="{name}">\n    <inertial><origin xyz="{f(*c)}"/><mass value="{m:g}"/>'
            f'<inertia ixx="{ixx:.10g}" ixy="{ixy:.10g}" ixz="{ixz:.10g}" iyy="{iyy:.10g}" '
            f'iyz="{iyz:.10g}" izz="{izz:.10g}"/></inertial>{geoms}\n  </link>\n')


def joint(row, side):
    name, parent, child, xyz, roll, axis, rng, effort = row
    pre = "" if side is None else side + "_"
    s = -1 if side == "right" else 1
    lo, hi = rng
    if side == "right" and axis in "xz":
        lo, hi = -hi, -lo
    p = parent if parent in ("pelvis", "torso_link") else pre + parent
    return (f'  <joint name="{pre}{name}_joint" type="revolute"><parent link="{p}"/>'
            f'<child link="{pre}{child}"/><origin xyz="{f(xyz[0], s * xyz[1], xyz[2])}" '
            f'rpy="{f(s * roll, 0, 0)}"/><axis xyz="{AXES[axis]}"/>'
            f'<limit lower="{lo:.10g}" upper="{hi:.10g}" effort="{effort:g}" velocity="{VELOCITY[name]:g}"/>'
            f'</joint>\n')


def urdf():
    out = ['<?xml version="1.0"?>\n<!-- H1_2-like humanoid for cpwalk. GENERATED by generate.py:'
           ' edit that, not this file.\n     Numbers from Unitree\'s H1_2 description (README.md,'
           ' "Source"); primitive collision\n     geoms, no meshes. Import it with import.yaml'
           ' (docs/porting.md). -->\n<robot name="h1_2_like">\n', link("pelvis", "pelvis", None)]
    for side in ("left", "right"):
        for row in LEG:
            out += [link(f"{side}_{row[2]}", row[2], side), joint(row, side)]
    out += [link("torso_link", "torso_link", None), joint(TORSO, None)]
    for side in ("left", "right"):
        for row in ARM:
            out += [link(f"{side}_{row[2]}", row[2], side), joint(row, side)]
    return "".join(out) + "</robot>\n"


def import_model(cpwalk, here):
    """Runs `cpwalk robot import` on the URDF and keeps its three files here: model.xml as
    h1_2_like.xml (the import's absolute paths made the repository's: the source in the comment,
    no meshdir since there are no meshes), robot.yaml and controller.yaml unchanged."""
    root = os.path.dirname(os.path.dirname(here))
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([cpwalk, "robot", "import", os.path.join(here, "h1_2_like.urdf"), "--config",
                        os.path.join(here, "import.yaml"), "--out", out], check=True)
        with open(os.path.join(out, "model.xml")) as fh:
            xml = fh.read()
        xml = xml.replace(os.path.join(here, "h1_2_like.urdf"), "models/h1_2_like/h1_2_like.urdf")
        xml = re.sub(r' meshdir="[^"]*"', "", xml, count=1)
        assert root not in xml, "an absolute path left in the imported model"
        with open(os.path.join(here, "h1_2_like.xml"), "w") as fh:
            fh.write(xml)
        for name in ("robot.yaml", "controller.yaml"):
            shutil.copy(os.path.join(out, name), os.path.join(here, name))
    print("imported", os.path.join(here, "h1_2_like.xml"), "robot.yaml controller.yaml")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "h1_2_like.urdf")
    with open(path, "w") as fh:
        fh.write(urdf())
    total = sum(INERTIAL[k][0] for k in INERTIAL if k not in ("pelvis", "torso_link")) * 2 \
        + INERTIAL["pelvis"][0] + INERTIAL["torso_link"][0]
    print("wrote", path, f"(total mass {total:.3f} kg)")
    if len(sys.argv) == 3 and sys.argv[1] == "--import":  # --import build/apps/cli/cpwalk
        import_model(sys.argv[2], here)
