# The import config of icub_like_source.xml (`cpwalk robot import`, docs/porting.md): what a
# program cannot guess from the model. The servo table is README.md's "Actuators".
name: icub-like
root_body: pelvis
chest: chest
torso_yaw: torso_yaw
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
  sole_geom: l_sole_geom
right_leg:
  hip_pitch: r_hip_pitch
  hip_roll: r_hip_roll
  hip_yaw: r_hip_yaw
  knee: r_knee
  ankle_pitch: r_ankle_pitch
  ankle_roll: r_ankle_roll
  foot: r_foot
  sole_geom: r_sole_geom
servos:  # first match wins
  - {match: hip_pitch, kp: 3000, kv: 30, torque_limit: 55.5, damping: 5, armature: 0.03}
  - {match: hip_, kp: 3000, kv: 30, torque_limit: 37, damping: 5, armature: 0.03}
  - {match: knee, kp: 3000, kv: 30, torque_limit: 37, damping: 5, armature: 0.03}
  - {match: ankle_, kp: 3000, kv: 30, torque_limit: 37, damping: 5, armature: 0.03}
  - {match: torso_yaw, kp: 300, kv: 60, torque_limit: 25, damping: 3, armature: 0.03}
  - {match: torso_, kp: 400, kv: 60, torque_limit: 40, damping: 3, armature: 0.03}
  - {match: shoulder_yaw, kp: 30, kv: 2, torque_limit: 10, damping: 1, armature: 0.01}
  - {match: elbow, kp: 30, kv: 2, torque_limit: 10, damping: 1, armature: 0.01}
  - {match: shoulder_, kp: 60, kv: 2, torque_limit: 20, damping: 1, armature: 0.01}
posture:  # the arms of walk_ready (rad): shoulder pitch -10 deg, roll 12 deg, elbow 25 deg
  - {joint: l_shoulder_pitch, value: -0.174532925}
  - {joint: l_shoulder_roll, value: 0.209439510}
  - {joint: l_elbow, value: 0.436332313}
  - {joint: r_shoulder_pitch, value: -0.174532925}
  - {joint: r_shoulder_roll, value: 0.209439510}
  - {joint: r_elbow, value: 0.436332313}
knee_bend: 0.4707507  # rad (27.0 deg): README.md "Keyframe", the shipped robot's CoM height 0.56 m
