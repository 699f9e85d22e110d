# The import config of icub.urdf (`cpwalk robot import models/icub/icub.urdf --config
# models/icub/import.yaml --out models/icub`, docs/porting.md). Names are icub-models'.
# README.md, "Import" says where each choice comes from.
name: icub
root_body: root_link
chest: chest
torso_yaw: ''            # iCub's joint is already named torso_yaw; its axis points down (README.md)
left_hand: l_hand
right_hand: r_hand
imu_pos: [0, 0, 0]
left_leg:
  hip_pitch: l_hip_pitch
  hip_roll: l_hip_roll
  hip_yaw: l_hip_yaw
  knee: l_knee
  ankle_pitch: l_ankle_pitch
  ankle_roll: l_ankle_roll
  foot: l_foot
  sole_geom: ''          # the foot's collision box (0.16 x 0.072 m) is the sole
right_leg:
  hip_pitch: r_hip_pitch
  hip_roll: r_hip_roll
  hip_yaw: r_hip_yaw
  knee: r_knee
  ankle_pitch: r_ankle_pitch
  ankle_roll: r_ankle_roll
  foot: r_foot
  sole_geom: ''
servos:  # first match wins; torque_limit 0 = the URDF's effort (the legs: 55.5 / 37 N m)
  - {match: hip_, kp: 3000, kv: 30, torque_limit: 0, damping: 5, armature: 0.03}
  - {match: knee, kp: 3000, kv: 30, torque_limit: 0, damping: 5, armature: 0.03}
  - {match: ankle_, kp: 3000, kv: 30, torque_limit: 0, damping: 5, armature: 0.03}
  - {match: torso_yaw, kp: 300, kv: 60, torque_limit: 25, damping: 3, armature: 0.03}
  - {match: torso_, kp: 400, kv: 60, torque_limit: 40, damping: 3, armature: 0.03}
  - {match: neck_, kp: 50, kv: 2, torque_limit: 10, damping: 1, armature: 0.01}
  - {match: shoulder_yaw, kp: 30, kv: 2, torque_limit: 10, damping: 1, armature: 0.01}
  - {match: elbow, kp: 30, kv: 2, torque_limit: 10, damping: 1, armature: 0.01}
  - {match: shoulder_, kp: 60, kv: 2, torque_limit: 20, damping: 1, armature: 0.01}
  - {match: wrist_, kp: 10, kv: 0.5, torque_limit: 5, damping: 0.5, armature: 0.005}
posture:  # icub-models' initial arm configuration (shoulder pitch, roll, yaw, elbow), rad
  - {joint: l_shoulder_pitch, value: -0.52}
  - {joint: l_shoulder_roll, value: 0.52}
  - {joint: l_elbow, value: 0.785}
  - {joint: r_shoulder_pitch, value: -0.52}
  - {joint: r_shoulder_roll, value: 0.52}
  - {joint: r_elbow, value: 0.785}
knee_bend: 0.4707507     # rad (27.0 deg), as icub_like's (README.md, "Keyframe")
