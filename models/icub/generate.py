#!/usr/bin/env python3
"""Writes icub.urdf, the iCub 2.5 humanoid (run: /usr/bin/python3 models/icub/generate.py).

The numbers below are facts taken from robotology's icub-models (licence CC BY-SA 4.0, as its
iCub/package.xml states; see README.md): the model iCub/robots/iCubGazeboV2_5/model.urdf at commit
118ca2347320a66667a2a3c4beee024a52f0741b (kinematic tree, joint origins, axes, limits and
efforts, link masses, centres of mass and inertias, the feet's collision boxes), and, for the
inertias that icub-models enlarged for Gazebo's stability, the CAD values of the same robot
class, iCub/robots/iCubGenova04/model.urdf at the same commit (README.md, "Inertias"). They are
retyped here as tables (6 significant digits); no file or text of icub-models is copied. The URDF
this script writes is cpwalk's own: the massless frames (skin, DH, contact, sensor frames) and the
Gazebo/YARP plugins are left out, every collision mesh is replaced by a primitive (README.md,
"Collision geometry"), and the root link's frame is turned by 180 deg about z so that the robot
faces +x (iCub's root_link has x backward, y right).

`cpwalk robot import models/icub/icub.urdf --config models/icub/import.yaml --out models/icub`
then writes model.xml, robot.yaml and controller.yaml (README.md).
"""
import math
import os
import sys

# ---------------------------------------------------------------- which inertias
# "cad": the CAD inertias for the links icub-models set to 0.01 kg m^2 (the shipped choice,
# measured in README.md "Inertias"); "gazebo": icub-models' published 0.01 kg m^2.
INERTIAS = "cad"

# ---------------------------------------------------------------- links
# name: (mass kg, CoM xyz m, inertial rpy rad, (ixx, ixy, ixz, iyy, iyz, izz) kg m^2),
# in the link's own frame, as in iCubGazeboV2_5 (root_link: before the 180 deg turn).
H = math.pi / 2
LINKS = {
    "root_link": (5.09143, (0.0248821, 0.000103947, -0.0440806), (H, 0, -H),
                  (0.0139679, -5.93488e-06, -1.55458e-05, 0.0202112, -0.00170968, 0.0249124)),
    "r_hip_1": (0.919978, (-0.0005145, -0.0380753, -7.1e-05), (H, 0, H),
                (0.000404268, -1.26852e-06, 1.11055e-06, 0.000574741, -7.69474e-07, 0.000580025)),
    "r_hip_2": (0.413242, (-0.0009315, 8.1e-06, -0.044809), (H, 0, H),
                (0.00046914, -4.76597e-08, 7.12496e-08, 0.000277108, 3.3401e-06, 0.000303891)),
    "r_hip_3": (0.126212, (-0.000123, -0.0002823, 0.008718), (-H, 0, -H),
                (0.01, 2.67901e-07, -4.41463e-09, 0.01, 3.32338e-08, 0.01)),
    "r_upper_leg": (1.8035, (0.0034, -2.91e-05, -0.078954), (H, 0, H),
                    (0.00647751, 0.000129579, 5.48205e-06, 0.00145938, -0.000136613, 0.00646721)),
    "r_lower_leg": (1.472, (0.0012364, -0.0035131, -0.088794), (H, 0, H),
                    (0.00423993, 0.000228815, -5.55646e-05, 0.00152095, -0.000264133, 0.00457359)),
    "r_ankle_1": (0.6803, (0.0151436, -0.0008686, 4.2e-05), (H, 0, H),
                  (0.000404619, 7.49819e-07, -3.01349e-05, 0.000448634, 2.57267e-06, 0.000308236)),
    "r_ankle_2": (0.265122, (0.0011446, 3.6e-06, -0.03852), (H, 0, H),
                  (0.01, -4.74606e-08, 4.94571e-08, 0.01, -4.29975e-06, 0.01)),
    "r_foot": (0.382866, (0.0336001, 0.0053719, -0.001147), (-H, 0, -H),
               (0.00120946, 3.74585e-07, -5.78759e-05, 0.00141439, -7.80325e-06, 0.000273599)),
    "l_hip_1": (0.919725, (-0.0005108, 0.0380923, -8.3e-05), (H, 0, H),
                (0.000404539, 1.18502e-06, -9.64514e-07, 0.000573315, -1.06028e-06, 0.000578982)),
    "l_hip_2": (0.415987, (-0.0011063, 1.73e-05, -0.044574), (H, 0, H),
                (0.000475741, 2.89355e-07, -6.72876e-08, 0.000279828, 6.7417e-06, 0.000307828)),
    "l_hip_3": (0.126212, (-0.0001229, -0.0002823, 0.008718), (-H, 0, -H),
                (0.01, 2.67901e-07, -4.41463e-09, 0.01, 3.32338e-08, 0.01)),
    "l_upper_leg": (1.8084, (0.0033869, 0.0001018, -0.078916), (H, 0, H),
                    (0.00648513, -0.000124211, -3.97399e-06, 0.00146251, -0.000136818, 0.00647619)),
    "l_lower_leg": (1.4724, (0.0009998, 0.0034969, -0.088567), (H, 0, H),
                    (0.00423699, -0.000239615, 6.76166e-05, 0.00152221, -0.000233143, 0.00457007)),
    "l_ankle_1": (0.6798, (0.0151531, 0.000902, 4.2e-05), (H, 0, H),
                  (0.000404474, -1.13226e-06, 3.04665e-05, 0.000447887, 2.57266e-06, 0.000307603)),
    "l_ankle_2": (0.265122, (0.0011447, 3.6e-06, -0.03852), (H, 0, H),
                  (0.01, -4.74606e-08, 4.94571e-08, 0.01, -4.29975e-06, 0.01)),
    "l_foot": (0.382968, (0.0336669, -0.0053735, -0.001164), (-H, 0, -H),
               (0.00121242, -3.69533e-07, 5.79273e-05, 0.00141712, -7.64972e-06, 0.000273846)),
    "torso_1": (0.67144, (0.0270921, 0.0291480, -0.0004398), (0, 0, 0),
                (0.00040911, -1.04522e-06, -1.02516e-06, 0.000384141, 6.50708e-06, 0.000299445)),
    "torso_2": (0.425685, (-0.000113508, 0.0361525, 0.0570963), (0, 0, 0),
                (0.000829234, 2.37006e-08, 9.25231e-08, 0.000436517, -1.74814e-07, 0.000604802)),
    "chest": (7.638, (0.000188619, 0.073091, -0.0472381), (0, 0, 0),
              (0.0430325, 2.91075e-05, 0.000181985, 0.0440836, -0.000429106, 0.0260563)),
    "neck_1": (0.125793, (0.0143706, 0.006567, -0.0063842), (0, 0, 0),
               (0.01, 8.09156e-08, -3.74998e-08, 0.01, 9.39717e-06, 0.01)),
    "neck_2": (0.177087, (-8.8573e-05, 0.035225, -0.0195453), (0, 0, 0),
               (0.01, -5.25591e-07, 4.68307e-07, 0.01, 9.81476e-06, 0.01)),
    "head": (1.50691, (-0.000574158, 0.113511, -0.0075392), (0, 0, 0),
             (0.00680478, -1.60267e-05, 7.28166e-05, 0.00634736, 0.000292091, 0.00478116)),
    "r_shoulder_1": (0.114862, (-0.0122656, 3.2e-05, -0.00321064), (0, 0, 0),
                     (0.01, -1.65173e-08, -3.55626e-06, 0.01, -6.13337e-08, 0.01)),
    "r_shoulder_2": (0.238162, (-0.0214142, 0.000271725, -0.0194402), (0, 0, 0),
                     (0.01, -1.12091e-07, 1.02574e-05, 0.01, 1.19785e-06, 0.01)),
    "r_shoulder_3": (0.35913, (-0.0267621, -7e-06, 0.0146999), (0, 0, 0),
                     (0.01, 3.60361e-07, 4.94445e-05, 0.01, 2.65919e-07, 0.01)),
    "r_upper_arm": (0.745104, (-0.006087, 0.000126, 0.0293121), (0, 1.309, 0),
                    (0.000509527, 1.19292e-06, -1.17426e-05, 0.000668487, 1.13363e-06, 0.000599254)),
    "r_elbow_1": (0.267903, (-0.00673913, 0.0188019, -0.00465769), (0, 0, 0),
                  (0.01, 7.36974e-06, -1.04536e-05, 0.01, 3.92498e-06, 0.01)),
    "r_forearm": (0.6347, (-0.0404391, -0.000328, 0.00532733), (0, 0, 0),
                  (0.000370044, -1.65419e-06, 0.00010538, 0.000672279, 1.1456e-06, 0.000553637)),
    "r_wrist_1": (0.0362615, (0.000986102, -0.001176, 0.00410133), (0, 0, 0),
                  (0.01, -3.10462e-08, -9.44554e-07, 0.01, -1.59685e-07, 0.01)),
    "r_hand": (0.248289, (-0.0646682, 0.0056002, 0.0226813), (0, 0, 0),
               (0.01, -2.3536e-06, 3.61526e-05, 0.01, 2.07146e-05, 0.01)),
    "l_shoulder_1": (0.114882, (-0.008985, -3.3e-05, -0.0088998), (0, 0, 0),
                     (0.01, -1.77064e-08, 3.55951e-06, 0.01, 6.57597e-08, 0.01)),
    "l_shoulder_2": (0.238162, (0.0214746, 0.000268958, -0.0194107), (0, 0, 0),
                     (0.01, 1.19701e-07, -1.29687e-05, 0.01, 1.20112e-06, 0.01)),
    "l_shoulder_3": (0.35913, (0.0267984, -1.6e-05, 0.0146957), (0, 0, 0),
                     (0.01, -2.22441e-07, -4.95846e-05, 0.01, 1.07538e-07, 0.01)),
    "l_upper_arm": (0.746799, (-0.006121, -0.000189, 0.0293684), (0, -1.309, -math.pi),
                    (0.000509731, -6.90767e-07, 1.20048e-05, 0.00067086, 3.11833e-06, 0.000601202)),
    "l_elbow_1": (0.267903, (0.00673913, 0.0303019, -0.00465769), (0, 0, 0),
                  (0.01, -7.37159e-06, 1.04505e-05, 0.01, 3.9319e-06, 0.01)),
    "l_forearm": (0.636185, (0.0404512, -0.000686, 0.00532363), (0, 0, 0),
                  (0.000371447, 4.34562e-06, -0.000105871, 0.000674229, 4.05222e-06, 0.000557115)),
    "l_wrist_1": (0.0362152, (-0.000981314, -0.001178, 0.00408346), (0, 0, 0),
                  (0.01, 3.08362e-08, 9.42153e-07, 0.01, -1.58924e-07, 0.01)),
    "l_hand": (0.247806, (0.064768, 0.0056304, 0.0226602), (0, 0, 0),
               (0.01, 2.96453e-06, -3.68906e-05, 0.01, 2.06885e-05, 0.01)),
}

# The diagonal (ixx, iyy, izz) of the CAD inertias (iCubGenova04) of the links above whose
# published diagonal is 0.01; the off-diagonal terms are the same in both models. The left wrist
# and hand take the right ones' (mirror images; the left ones were not transcribed).
CAD_DIAGONAL = {
    "r_hip_3": (3.27938e-05, 5.69957e-05, 3.26449e-05),
    "l_hip_3": (3.27938e-05, 5.69957e-05, 3.26449e-05),
    "r_ankle_2": (0.000327222, 0.000248285, 0.000150937),
    "l_ankle_2": (0.000327222, 0.000248285, 0.000150937),
    "neck_1": (4.0647e-05, 3.881e-05, 4.7535e-05),
    "neck_2": (0.000117943, 4.04013e-05, 0.000105186),
    "r_shoulder_1": (2.24541e-05, 2.29582e-05, 1.00116e-05),
    "l_shoulder_1": (2.24676e-05, 2.29712e-05, 1.00139e-05),
    "r_shoulder_2": (0.000158626, 0.000206526, 0.000104956),
    "l_shoulder_2": (0.000159621, 0.000222574, 0.000120056),
    "r_shoulder_3": (0.000142333, 0.000197746, 0.000151821),
    "l_shoulder_3": (0.00014245, 0.000197807, 0.000151706),
    "r_elbow_1": (8.13344e-05, 5.86947e-05, 9.68353e-05),
    "l_elbow_1": (8.13352e-05, 5.86823e-05, 9.68469e-05),
    "r_wrist_1": (5.57722e-06, 5.29845e-06, 1.87724e-06),
    "l_wrist_1": (5.57722e-06, 5.29845e-06, 1.87724e-06),
    "r_hand": (0.000162381, 0.00043138, 0.00030575),
    "l_hand": (0.000162381, 0.00043138, 0.00030575),
}

# ---------------------------------------------------------------- joints
# (name, parent, child, origin xyz, origin rpy, axis, (lower, upper) rad or None, effort N m);
# None: a fixed joint (the force/torque sensor mounts join links that carry mass). Efforts of
# 50000 in the source (torso, neck, arms: not physical) are written as such; import.yaml gives
# those joints their torque limits.
P = math.pi
E = 50000.0
JOINTS = [
    ("r_hip_pitch", "root_link", "r_hip_1", (0.0064515, 0.026, -0.119913), (0, 0, -P), (0, -1, 0),
     (-0.785398, 2.33874), 55.5),
    ("r_hip_roll", "r_hip_1", "r_hip_2", (0, -0.0441, 0), (0, 0, 0), (-1, 0, 0),
     (-0.349066, 2.0944), 37.0),
    ("r_leg_ft_sensor", "r_hip_2", "r_hip_3", (-0.0009363, 1.39e-05, -0.0743), (P, 0, 0), None,
     None, 0),
    ("r_hip_yaw", "r_hip_3", "r_upper_leg", (0, 0, 0.0144), (-P, 0, 0), (0, 0, -1),
     (-1.39626, 1.39626), 37.0),
    ("r_knee", "r_upper_leg", "r_lower_leg", (0, 0, -0.145825), (0, 0, 0), (0, -1, 0),
     (-2.16421, 0.0698132), 37.0),
    ("r_ankle_pitch", "r_lower_leg", "r_ankle_1", (0, 0, -0.2005), (0, 0, 0), (0, 1, 0),
     (-0.610865, 0.610865), 37.0),
    ("r_ankle_roll", "r_ankle_1", "r_ankle_2", (0, 0, 0), (0, 0, 0), (-1, 0, 0),
     (-0.436332, 0.436332), 37.0),
    ("r_foot_ft_sensor", "r_ankle_2", "r_foot", (-0.0035, 0, -0.0605), (P, 0, 0), None, None, 0),
    ("l_hip_pitch", "root_link", "l_hip_1", (0.0064515, -0.026, -0.119913), (0, 0, -P),
     (0, -1, 0), (-0.785398, 2.33874), 55.5),
    ("l_hip_roll", "l_hip_1", "l_hip_2", (0, 0.0441, 0), (0, 0, 0), (1, 0, 0),
     (-0.349066, 2.0944), 37.0),
    ("l_leg_ft_sensor", "l_hip_2", "l_hip_3", (-0.0008302, 7.52e-05, -0.0743), (P, 0, 0), None,
     None, 0),
    ("l_hip_yaw", "l_hip_3", "l_upper_leg", (0, 0, 0.0144), (-P, 0, 0), (0, 0, 1),
     (-1.39626, 1.39626), 37.0),
    ("l_knee", "l_upper_leg", "l_lower_leg", (0, 0, -0.145825), (0, 0, 0), (0, -1, 0),
     (-2.16421, 0.0698132), 37.0),
    ("l_ankle_pitch", "l_lower_leg", "l_ankle_1", (0, 0, -0.2005), (0, 0, 0), (0, 1, 0),
     (-0.610865, 0.610865), 37.0),
    ("l_ankle_roll", "l_ankle_1", "l_ankle_2", (0, 0, 0), (0, 0, 0), (1, 0, 0),
     (-0.436332, 0.436332), 37.0),
    ("l_foot_ft_sensor", "l_ankle_2", "l_foot", (-0.0035, 0, -0.0605), (P, 0, 0), None, None, 0),
    ("torso_pitch", "root_link", "torso_1", (0, 0.0270463, 0), (H, 0, -H), (1, 0, 0),
     (-0.349066, 1.22173), E),
    ("torso_roll", "torso_1", "torso_2", (0.0270463, 0.032, -0.0573446), (0, 0, 0), (0, 0, -1),
     (-0.523599, 0.523599), E),
    ("torso_yaw", "torso_2", "chest", (0, 0.05, 0.0628421), (0, 0, 0), (0, -1, 0),
     (-0.872665, 0.872665), E),
    ("neck_pitch", "chest", "neck_1", (-0.0143, 0.172797, 0.0053118), (0, 0, 0), (-1, 0, 0),
     (-0.698132, 0.383972), E),
    ("neck_roll", "neck_1", "neck_2", (0.0143, 0.0095, 0.02080), (0, 0, 0), (0, 0, 1),
     (-0.349066, 0.349066), E),
    ("neck_yaw", "neck_2", "head", (0, -0.022344, -0.02080), (0, 0, 0), (0, 1, 0),
     (-0.872665, 0.872665), E),
    ("r_shoulder_pitch", "chest", "r_shoulder_1", (-0.120016, 0.0928, 0.0079693),
     (0, -0.523599, P), (-0.965926, 0, 0.258819), (-1.66679, 0.174533), E),
    ("r_shoulder_roll", "r_shoulder_1", "r_shoulder_2", (-0.00758047, 0, 0.0142102),
     (-0.270598, -0.25268, -1.50156), (-0.258819, 0, -0.965926), (0.0, 2.80649), E),
    ("r_shoulder_yaw", "r_shoulder_2", "r_shoulder_3", (-0.0253461, 2.3e-07, -0.00538765),
     (-0.25269, 0.00851862, 0.0670399), (0.965926, 0, -0.258819), (-0.645772, 1.39626), E),
    ("r_arm_ft_sensor", "r_shoulder_3", "r_upper_arm", (-0.0508973, 0, 0.029167),
     (0, -1.309, 0), None, None, 0),
    ("r_elbow", "r_upper_arm", "r_elbow_1", (0, -0.0224999, 0.07926), (0, 1.309, 0), (0, 1, 0),
     (0.261799, 1.85005), E),
    ("r_wrist_prosup", "r_elbow_1", "r_forearm", (-0.0384624, 0.0224999, -0.00522317), (0, 0, 0),
     (0.965926, 0, -0.258819), (-1.0472, 1.0472), E),
    ("r_wrist_pitch", "r_forearm", "r_wrist_1", (-0.103505, 7e-06, 0.0251977), (0, 0, 0),
     (0.258819, 0, 0.965926), (-1.39626, 0.436332), E),
    ("r_wrist_yaw", "r_wrist_1", "r_hand", (0.000634106, -0.0194999, 0.00236652), (0, 0, 0),
     (0, 1, 0), (-0.349066, 0.436332), E),
    ("l_shoulder_pitch", "chest", "l_shoulder_1", (0.120016, 0.0928, 0.0079693), (0, 0, 0),
     (0.965926, 0, 0.258819), (-1.66679, 0.174533), E),
    ("l_shoulder_roll", "l_shoulder_1", "l_shoulder_2", (-0.013671, 0, 0.0085204),
     (0.270597, 0.25268, -1.50156), (-0.258819, 0, 0.965926), (0.0, 2.80649), E),
    ("l_shoulder_yaw", "l_shoulder_2", "l_shoulder_3", (0.0253143, 1.1e-07, -0.00540062),
     (-0.25269, -0.00851862, -0.0670399), (0.965926, 0, 0.258819), (-0.645772, 1.39626), E),
    ("l_arm_ft_sensor", "l_shoulder_3", "l_upper_arm", (0.0509301, 0, 0.0291758),
     (0, -1.309, P), None, None, 0),
    ("l_elbow", "l_upper_arm", "l_elbow_1", (0, 0.0339999, 0.07926), (0, -1.309, -P), (0, -1, 0),
     (0.261799, 1.85005), E),
    ("l_wrist_prosup", "l_elbow_1", "l_forearm", (0.0384624, 0.0339999, -0.00522317), (0, 0, 0),
     (0.965926, 0, 0.258819), (-1.0472, 1.0472), E),
    ("l_wrist_pitch", "l_forearm", "l_wrist_1", (0.103428, 7e-06, 0.0254875), (0, 0, 0),
     (0.258819, 0, -0.965926), (-1.39626, 0.436332), E),
    ("l_wrist_yaw", "l_wrist_1", "l_hand", (-0.000634106, -0.0194999, 0.00236652), (0, 0, 0),
     (0, 1, 0), (-0.349066, 0.436332), E),
]

# Joint speed limits (rad/s) of the legs in the source (others: 50000); kept in the URDF.
VELOCITY = {"hip_pitch": 5.1}
LEG_VELOCITY = 7.64

# ---------------------------------------------------------------- collision geometry
# The source's feet collide through a box each (the fact kept, in the foot frame, whose z points
# down); every other link's collision is a CAD mesh there, replaced here by a primitive sized to
# the link (README.md, "Collision geometry"): (link, type, size, xyz, rpy) in the link's frame.
SOLE_BOX = (0.16, 0.072, 0.001)
COLLISION = [
    ("r_foot", "box", SOLE_BOX, (0.03, 0.005, 0.014), (0, 0, 0)),
    ("l_foot", "box", SOLE_BOX, (0.03, -0.005, 0.014), (0, 0, 0)),
    ("root_link", "box", (0.10, 0.18, 0.10), (-0.025, 0, -0.045), (0, 0, 0)),  # turned frame
    ("r_upper_leg", "cylinder", (0.045, 0.11), (0, 0, -0.075), (0, 0, 0)),
    ("l_upper_leg", "cylinder", (0.045, 0.11), (0, 0, -0.075), (0, 0, 0)),
    ("r_lower_leg", "cylinder", (0.04, 0.16), (0, 0, -0.095), (0, 0, 0)),
    ("l_lower_leg", "cylinder", (0.04, 0.16), (0, 0, -0.095), (0, 0, 0)),
    ("chest", "box", (0.20, 0.18, 0.13), (0, 0.075, -0.04), (0, 0, 0)),  # chest y: up
    ("head", "sphere", (0.07,), (0, 0.11, -0.01), (0, 0, 0)),
    ("r_upper_arm", "cylinder", (0.03, 0.12), (0, 0, 0.02), (0, 0, 0)),
    ("l_upper_arm", "cylinder", (0.03, 0.12), (0, 0, 0.02), (0, 0, 0)),
    ("r_forearm", "cylinder", (0.028, 0.10), (-0.05, 0, 0.012), (0, -1.309, 0)),
    ("l_forearm", "cylinder", (0.028, 0.10), (0.05, 0, 0.012), (0, 1.309, 0)),
    ("r_hand", "box", (0.08, 0.025, 0.06), (-0.06, 0.005, 0.02), (0, -0.2618, 0)),
    ("l_hand", "box", (0.08, 0.025, 0.06), (0.06, 0.005, 0.02), (0, 0.2618, 0)),
]


# ---------------------------------------------------------------- rotations (URDF rpy)
def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y),
                              math.sin(y))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def matrix_rpy(m):
    p = math.asin(max(-1.0, min(1.0, -m[2][0])))
    if abs(math.cos(p)) > 1e-9:
        return (math.atan2(m[2][1], m[2][2]), p, math.atan2(m[1][0], m[0][0]))
    return (math.atan2(-m[1][2], m[1][1]), p, 0.0)


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(m, v):
    return tuple(sum(m[i][k] * v[k] for k in range(3)) for i in range(3))


TURN = rpy_matrix(0, 0, math.pi)  # the root link's frame turned to face +x


def turned(xyz, rpy):
    """A pose in root_link's frame expressed in the turned frame."""
    return apply(TURN, xyz), matrix_rpy(matmul(TURN, rpy_matrix(*rpy)))


# ---------------------------------------------------------------- URDF text
def f(*v):
    return " ".join(f"{x:.6g}" if abs(x) > 1e-12 else "0" for x in v)


def inertia(name):
    m, xyz, rpy, (ixx, ixy, ixz, iyy, iyz, izz) = LINKS[name]
    if INERTIAS == "cad" and name in CAD_DIAGONAL:
        ixx, iyy, izz = CAD_DIAGONAL[name]
    if name == "root_link":
        xyz, rpy = turned(xyz, rpy)
    return (f'    <inertial>\n      <origin xyz="{f(*xyz)}" rpy="{f(*rpy)}"/>\n'
            f'      <mass value="{m:.6g}"/>\n'
            f'      <inertia ixx="{ixx:.6g}" ixy="{ixy:.6g}" ixz="{ixz:.6g}" iyy="{iyy:.6g}" '
            f'iyz="{iyz:.6g}" izz="{izz:.6g}"/>\n    </inertial>\n')


def geometry(kind, size):
    if kind == "box":
        return f'<box size="{f(*size)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{size[0]:.6g}" length="{size[1]:.6g}"/>'
    return f'<sphere radius="{size[0]:.6g}"/>'


def link(name):
    out = f'  <link name="{name}">\n' + inertia(name)
    for (ln, kind, size, xyz, rpy) in COLLISION:
        if ln == name:
            out += (f'    <collision>\n      <origin xyz="{f(*xyz)}" rpy="{f(*rpy)}"/>\n'
                    f'      <geometry>{geometry(kind, size)}</geometry>\n    </collision>\n')
    return out + "  </link>\n"


def joint(j):
    name, parent, child, xyz, rpy, axis, rng, effort = j
    if parent == "root_link":
        xyz, rpy = turned(xyz, rpy)
    out = (f'  <joint name="{name}" type="{"fixed" if axis is None else "revolute"}">\n'
           f'    <origin xyz="{f(*xyz)}" rpy="{f(*rpy)}"/>\n'
           f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n')
    if axis is not None:
        leg = effort < 1000
        vel = VELOCITY.get(name[2:], LEG_VELOCITY) if leg else E
        out += (f'    <axis xyz="{f(*axis)}"/>\n'
                f'    <limit lower="{rng[0]:.6g}" upper="{rng[1]:.6g}" effort="{effort:g}" '
                f'velocity="{vel:g}"/>\n')
    return out + "  </joint>\n"


def urdf():
    head = ("<?xml version=\"1.0\"?>\n<!-- iCub 2.5 for cpwalk. GENERATED by generate.py from "
            "the facts of robotology/icub-models\n     (iCubGazeboV2_5, CC BY-SA 4.0; README.md)"
            f"; inertias: {INERTIAS}. Root frame: x forward, z up. -->\n")
    body = "".join(link(n) for n in LINKS) + "".join(joint(j) for j in JOINTS)
    return head + '<robot name="iCub">\n' + body + "</robot>\n"


def check_tree():
    children = [j[2] for j in JOINTS]
    assert sorted(children + ["root_link"]) == sorted(LINKS), "every link is a joint's child once"
    revolute = [j for j in JOINTS if j[5] is not None]
    assert len(revolute) == 32, len(revolute)
    total = sum(v[0] for v in LINKS.values())
    assert abs(total - 33.06) < 0.01, total


if __name__ == "__main__":
    if len(sys.argv) > 1:
        INERTIAS = sys.argv[1]  # "gazebo": the published inertias (README.md, "Inertias")
    check_tree()
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "icub.urdf")
    with open(out, "w") as fh:
        fh.write(urdf())
    print("wrote", out)
