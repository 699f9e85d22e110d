#!/usr/bin/env python3
"""Writes icub_like.xml (run: /usr/bin/python3 models/icub_like/generate.py).

The MJCF is generated so that the left and right sides stay exact mirror images. The keyframe
`walk_ready` (KEY below) was solved with MuJoCo for the CoM above the soles' midpoint and the
sole bottoms at z = 0 by solve_keyframe.cpp (see README.md, "Keyframe").
"""
import math
import os

D = math.radians

# ---------------------------------------------------------------- geometry (iCub 2.5, notes §4)
HIP_DZ, HIP_DY = 0.120, 0.070
THIGH, SHANK, ANKLE_SOLE = 0.2345, 0.2005, 0.0645
SOLE_LX, SOLE_LY, SOLE_T = 0.16, 0.072, 0.02
SOLE_CX = (0.1065 - 0.0535) / 2  # sole centre ahead of the ankle axis: 0.0265
SOLE_OUT = 0.005                 # sole centre outward of the ankle axis

# ---------------------------------------------------------------- masses (kg), total 33.1
M = dict(pelvis=5.1,
         hip_pitch_link=0.4, hip_roll_link=0.5, thigh=2.6, shank=1.7, ankle_link=0.2, foot=0.7,
         torso_pitch_link=0.3, torso_roll_link=0.3, chest=9.4, head=1.8,
         shoulder_pitch_link=0.3, shoulder_roll_link=0.2, upper_arm=0.9, forearm=0.45, hand=0.15)

# ---------------------------------------------------------------- joints: range (rad), torque limit
# Leg ranges: the iCub 2.5 "simulation description" (notes §4) with the signs of this model
# (which are iCub's: hip flexion +, hip abduction +, knee flexion -). Knee bends one way only.
LEG = [  # name, axis (left leg; the right leg mirrors roll and yaw axes), range, torque, kp
    ("hip_pitch",   (0, -1, 0), (D(-45), D(134)), 55.5, 3000),
    ("hip_roll",    (1, 0, 0),  (D(-20), D(120)), 37.0, 3000),
    ("hip_yaw",     (0, 0, 1),  (D(-80), D(80)),  37.0, 3000),
    ("knee",        (0, -1, 0), (D(-124), D(0)),  37.0, 3000),
    ("ankle_pitch", (0, -1, 0), (D(-35), D(35)),  37.0, 3000),
    ("ankle_roll",  (1, 0, 0),  (D(-25), D(25)),  37.0, 3000),
]
TORSO = [
    ("torso_pitch", (0, 1, 0), (D(-20), D(40)), 40.0, 400),
    ("torso_roll",  (1, 0, 0), (D(-25), D(25)), 40.0, 400),
    ("torso_yaw",   (0, 0, 1), (D(-40), D(40)), 25.0, 300),
]
ARM = [  # left arm; the right arm mirrors roll and yaw
    ("shoulder_pitch", (0, 1, 0),  (D(-95), D(10)),  20.0, 60),
    ("shoulder_roll",  (1, 0, 0),  (D(0), D(160)),   20.0, 60),
    ("shoulder_yaw",   (0, 0, 1),  (D(-37), D(80)),  10.0, 30),
    ("elbow",          (0, -1, 0), (D(15), D(106)),  10.0, 30),
]
DAMPING = dict(leg=5.0, torso=3.0, arm=1.0)
ARMATURE = dict(leg=0.03, torso=0.03, arm=0.01)
# Servo velocity gains kv (N·m·s/rad) of the PD position servos (README "Actuators").
KV = dict(leg=30.0, torso=60.0, arm=2.0)

# ---------------------------------------------------------------- keyframe (solved, see README)
KEY = dict(
    pelvis=(-0.004683531, 0.0, 0.607017133), hip_pitch=0.165044225, knee=-0.470750665,
    ankle_pitch=0.305706440,
    shoulder_pitch=D(-10), shoulder_roll=D(12), shoulder_yaw=0.0, elbow=D(25))


def f(*v):
    return " ".join(f"{x:.10g}" for x in v)


def box_inertia(m, a, b, c):  # full side lengths
    return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)


def rod_inertia(m, length, r):  # along z
    ixx = m * (3 * r * r + length * length) / 12
    return (ixx, ixx, m * r * r / 2)


def inertial(m, pos, I):
    return f'<inertial pos="{f(*pos)}" mass="{m:.6g}" diaginertia="{f(*I)}"/>'


def mirror_axis(axis, side):
    x, y, z = axis
    # Right side: pitch axes unchanged, roll and yaw axes negated (mirror-symmetric joint signs).
    return (x, y, z) if side == "l" else (-x, y, -z)


# PLAIN: write the importable source (icub_like_source.xml): bodies, joints, geoms and inertias
# only, without what `cpwalk robot import` adds (servos, damping, sites, sensors, floor, keyframe).
PLAIN = False


def joint(name, axis, rng, group):
    if PLAIN:
        return f'<joint name="{name}" axis="{f(*axis)}" range="{f(*rng)}"/>'
    return (f'<joint name="{name}" axis="{f(*axis)}" range="{f(*rng)}" '
            f'damping="{DAMPING[group]:g}" armature="{ARMATURE[group]:g}"/>')


def site(xml):
    return "" if PLAIN else xml


def leg(side):
    s = 1 if side == "l" else -1
    n = lambda j: f"{side}_{j}"
    ax = {j[0]: mirror_axis(j[1], side) for j in LEG}
    rg = {j[0]: j[2] for j in LEG}
    J = lambda j: joint(n(j), ax[j], rg[j], "leg")
    foot_geoms = (
        f'<geom name="{n("sole_geom")}" class="sole" type="box" size="{f(SOLE_LX/2, SOLE_LY/2, SOLE_T/2)}" '
        f'pos="{f(SOLE_CX, s*SOLE_OUT, -ANKLE_SOLE + SOLE_T/2)}"/>\n'
        f'            <geom name="{n("ankle_geom")}" type="box" size="0.035 0.03 0.02" '
        f'pos="{f(0.0, 0, -ANKLE_SOLE + SOLE_T + 0.02)}"/>')
    return f'''
    <body name="{n("hip_pitch_link")}" pos="{f(0, s*HIP_DY, -HIP_DZ)}">
      {J("hip_pitch")}
      {inertial(M["hip_pitch_link"], (0, 0, 0), (6e-4, 6e-4, 6e-4))}
      <geom type="sphere" size="0.045" class="link"/>
      <body name="{n("hip_roll_link")}">
        {J("hip_roll")}
        {inertial(M["hip_roll_link"], (0, 0, -0.02), (8e-4, 8e-4, 8e-4))}
        <body name="{n("thigh")}">
          {J("hip_yaw")}
          {inertial(M["thigh"], (0, 0, -0.10), rod_inertia(M["thigh"], THIGH, 0.05))}
          <geom type="capsule" size="0.048" fromto="0 0 -0.04 0 0 {-THIGH + 0.03:.6g}" class="link"/>
          <body name="{n("shank")}" pos="0 0 {-THIGH:.6g}">
            {J("knee")}
            {inertial(M["shank"], (0, 0, -0.08), rod_inertia(M["shank"], SHANK, 0.04))}
            <geom type="capsule" size="0.04" fromto="0 0 -0.01 0 0 {-SHANK + 0.03:.6g}" class="link"/>
            <body name="{n("ankle_link")}" pos="0 0 {-SHANK:.6g}">
              {J("ankle_pitch")}
              {inertial(M["ankle_link"], (0, 0, 0), (1e-4, 1e-4, 1e-4))}
              <body name="{n("foot")}">
                {J("ankle_roll")}
                {inertial(M["foot"], (0.02, s*0.004, -0.045), box_inertia(M["foot"], 0.16, 0.07, 0.04))}
                {foot_geoms}
                {site(f'<site name="{n("sole")}" pos="{f(SOLE_CX, s*SOLE_OUT, -ANKLE_SOLE)}" size="0.01" rgba="1 0.2 0.2 1"/>')}
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>'''


def arm(side):
    s = 1 if side == "l" else -1
    n = lambda j: f"{side}_{j}"
    ax = {j[0]: mirror_axis(j[1], side) for j in ARM}
    rg = {j[0]: j[2] for j in ARM}
    J = lambda j: joint(n(j), ax[j], rg[j], "arm")
    UA, FA = 0.152, 0.137
    return f'''
        <body name="{n("shoulder_pitch_link")}" pos="{f(0, s*0.115, 0.225)}">
          {J("shoulder_pitch")}
          {inertial(M["shoulder_pitch_link"], (0, 0, 0), (2e-4, 2e-4, 2e-4))}
          <geom type="sphere" size="0.035" class="link"/>
          <body name="{n("shoulder_roll_link")}">
            {J("shoulder_roll")}
            {inertial(M["shoulder_roll_link"], (0, 0, 0), (1e-4, 1e-4, 1e-4))}
            <body name="{n("upper_arm")}">
              {J("shoulder_yaw")}
              {inertial(M["upper_arm"], (0, 0, -0.07), rod_inertia(M["upper_arm"], UA, 0.03))}
              <geom type="capsule" size="0.03" fromto="0 0 -0.03 0 0 {-UA + 0.01:.6g}" class="link"/>
              <body name="{n("forearm")}" pos="0 0 {-UA:.6g}">
                {J("elbow")}
                {inertial(M["forearm"], (0, 0, -0.06), rod_inertia(M["forearm"], FA, 0.025))}
                <geom type="capsule" size="0.025" fromto="0 0 0 0 0 {-FA + 0.01:.6g}" class="link"/>
                <body name="{n("hand")}" pos="0 0 {-FA:.6g}">
                  {inertial(M["hand"], (0, 0, -0.04), (1.5e-4, 1.5e-4, 0.8e-4))}
                  <geom type="box" size="0.012 0.03 0.045" pos="0 0 -0.045" class="link" rgba="0.9 0.75 0.6 1"/>
                  {site(f'<site name="{n("hand")}" pos="0 0 0" size="0.01" rgba="0.2 1 0.2 1"/>')}
                </body>
              </body>
            </body>
          </body>
        </body>'''


def torso():
    J = lambda j: joint(j[0], j[1], j[2], "torso")
    return f'''
    <body name="torso_pitch_link" pos="0 0 0.045">
      {J(TORSO[0])}
      {inertial(M["torso_pitch_link"], (0, 0, 0), (2e-4, 2e-4, 2e-4))}
      <body name="torso_roll_link">
        {J(TORSO[1])}
        {inertial(M["torso_roll_link"], (0, 0, 0), (2e-4, 2e-4, 2e-4))}
        <body name="chest">
          {J(TORSO[2])}
          {inertial(M["chest"], (-0.01, 0, 0.09), box_inertia(M["chest"], 0.14, 0.2, 0.26))}
          <geom type="box" size="0.065 0.075 0.05" pos="0 0 0.06" class="link"/>
          <geom type="box" size="0.075 0.1 0.075" pos="-0.01 0 0.19" class="link" rgba="0.85 0.85 0.88 1"/>
          <body name="head" pos="0 0 0.255">
            {inertial(M["head"], (0.005, 0, 0.06), (0.006, 0.006, 0.005))}
            <geom type="capsule" size="0.025" fromto="0 0 0 0 0 0.03" class="link"/>
            <geom type="sphere" size="0.065" pos="0.01 0 0.06" class="link" rgba="0.95 0.95 0.95 1"/>
            <geom type="box" size="0.008 0.045 0.012" pos="0.07 0 0.07" class="link" rgba="0.1 0.1 0.1 1"/>
          </body>
          {arm("l")}
          {arm("r")}
        </body>
      </body>
    </body>'''


def actuators():
    # A PD position servo per joint: torque = kp (ctrl - q) - kv qdot, clipped to the torque
    # limit. MuJoCo 2.2.2's <position> has no kv, hence <general> with an affine bias. A
    # controller that commands ctrl = q_ref + (kv / kp) qdot_ref gets kp (q_ref - q) + kv
    # (qdot_ref - qdot).
    out = []
    def add(name, rng, tau, kp, group):
        kv = KV[group]
        out.append(f'    <general name="{name}" joint="{name}" gainprm="{kp:g}" biastype="affine" '
                   f'biasprm="0 {-kp:g} {-kv:g}" ctrllimited="true" '
                   f'ctrlrange="{f(*rng)}" forcelimited="true" forcerange="{f(-tau, tau)}"/>')
    for side in "lr":
        for j in LEG:
            add(f"{side}_{j[0]}", j[2], j[3], j[4], "leg")
    for j in TORSO:
        add(*j[:1], j[2], j[3], j[4], "torso")
    for side in "lr":
        for j in ARM:
            add(f"{side}_{j[0]}", j[2], j[3], j[4], "arm")
    return "\n".join(out)


def keyframe():
    # Joint order = tree order: root, left leg, right leg, torso, left arm, right arm.
    # The keyframe is left/right symmetric: the same hip pitch/knee/ankle pitch on both legs
    # (pitch axes are not mirrored) and mirrored arms (same values: roll/yaw axes are mirrored).
    hp, kn, ap = KEY["hip_pitch"], KEY["knee"], KEY["ankle_pitch"]
    legq = [hp, 0, 0, kn, ap, 0]
    armq = [KEY["shoulder_pitch"], KEY["shoulder_roll"], KEY["shoulder_yaw"], KEY["elbow"]]
    q = list(KEY["pelvis"]) + [1, 0, 0, 0] + legq + legq + [0, 0, 0] + armq + armq
    ctrl = legq + legq + [0, 0, 0] + armq + armq
    return f'''    <key name="walk_ready"
         qpos="{f(*q)}"
         ctrl="{f(*ctrl)}"/>'''


def full_xml():
    return f'''<!-- iCub-like humanoid for cpwalk. GENERATED by generate.py: edit that, not this file.
     Written for cpwalk from the public iCub 2.5 facts in docs (formulation notes §4); primitive
     geoms, hand-set inertias. Frames: x forward, y left, z up; angles in radians. -->
<mujoco model="icub_like">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="implicit"/>
  <size nconmax="200" njmax="600"/>

  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.68 0.7 0.72"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.75 0.9" rgb2="0.95 0.95 1"
             width="256" height="256"/>
  </asset>

  <default>
    <geom contype="2" conaffinity="0" condim="3" friction="0.9 0.005 0.0001"
          rgba="0.55 0.57 0.62 1"/>
    <default class="link"/>
    <default class="sole">
      <geom contype="1" conaffinity="0" rgba="0.15 0.15 0.18 1"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="1 -1 3" dir="-0.3 0.3 -1" directional="true" diffuse="0.7 0.7 0.7"
           castshadow="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" conaffinity="3"
          friction="0.9 0.005 0.0001" solref="0.02 1" solimp="0.95 0.99 0.001"/>

    <body name="pelvis" pos="0 0 {HIP_DZ + THIGH + SHANK + ANKLE_SOLE:.6g}">
      <freejoint name="root"/>
      {inertial(M["pelvis"], (0, 0, -0.065), box_inertia(M["pelvis"], 0.13, 0.2, 0.12))}
      <geom type="box" size="0.06 0.09 0.055" pos="0 0 -0.04" class="link" rgba="0.3 0.32 0.38 1"/>
      <site name="imu" pos="0 0 0" size="0.012" rgba="0.2 0.2 1 1"/>
      <camera name="track" mode="trackcom" pos="1.7 -1.7 0.25"
              xyaxes="0.7071 0.7071 0 -0.0746 0.0746 0.9944"/>
{leg("l")}
{leg("r")}
{torso()}
    </body>
  </worldbody>

  <actuator>
{actuators()}
  </actuator>

  <sensor>
    <force name="l_wrist_force" site="l_hand"/>
    <torque name="l_wrist_torque" site="l_hand"/>
    <force name="r_wrist_force" site="r_hand"/>
    <torque name="r_wrist_torque" site="r_hand"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <force name="l_foot_force" site="l_sole"/>
    <torque name="l_foot_torque" site="l_sole"/>
    <force name="r_foot_force" site="r_sole"/>
    <torque name="r_foot_torque" site="r_sole"/>
  </sensor>

  <keyframe>
{keyframe()}
  </keyframe>
</mujoco>
'''

def source_xml():
    """The importable source: kinematics, geometry and inertias only (models/icub_like/README.md,
    "As an importable source"); `cpwalk robot import` with import.yaml makes it a walking model."""
    global PLAIN
    PLAIN = True
    try:
        return f'''<!-- iCub-like humanoid, the importable source: bodies, joints, geoms and inertias only.
     GENERATED by generate.py. `cpwalk robot import models/icub_like/icub_like_source.xml
     --config models/icub_like/import.yaml --out DIR` adds servos, sites, sensors, floor and
     the standing keyframe (docs/porting.md). -->
<mujoco model="icub_like">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="link"/>
    <default class="sole"/>
  </default>
  <worldbody>
    <body name="pelvis" pos="0 0 {HIP_DZ + THIGH + SHANK + ANKLE_SOLE:.6g}">
      {inertial(M["pelvis"], (0, 0, -0.065), box_inertia(M["pelvis"], 0.13, 0.2, 0.12))}
      <geom type="box" size="0.06 0.09 0.055" pos="0 0 -0.04" class="link" rgba="0.3 0.32 0.38 1"/>
{leg("l")}
{leg("r")}
{torso()}
    </body>
  </worldbody>
</mujoco>
'''
    finally:
        PLAIN = False


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    for name, text in (("icub_like.xml", full_xml()), ("icub_like_source.xml", source_xml())):
        with open(os.path.join(here, name), "w") as fh:
            fh.write(text)
        print("wrote", os.path.join(here, name))
