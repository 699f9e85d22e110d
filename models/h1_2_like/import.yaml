# The import config of h1_2_like.urdf (`cpwalk robot import`, docs/porting.md): what a program
# cannot guess from the URDF. Names are the URDF's (Unitree's); README.md explains each choice.
name: h1_2-like
root_body: pelvis
chest: torso_link
torso_yaw: torso_joint
left_hand: ''               # the handless H1_2: no hands, no wrist sensors
right_hand: ''
imu_pos: [0, 0, 0]
left_leg:
  hip_pitch: left_hip_pitch_joint
  hip_roll: left_hip_roll_joint
  hip_yaw: left_hip_yaw_joint
  knee: left_knee_joint
  ankle_pitch: left_ankle_pitch_joint
  ankle_roll: left_ankle_roll_joint
  foot: left_ankle_roll_link
  sole_geom: ''             # the URDF's feet have no collision: the sole box is added
  sole_box: [0.22, 0.08, 0.02]
  sole_box_pos: [0.03, 0, -0.0368]
right_leg:
  hip_pitch: right_hip_pitch_joint
  hip_roll: right_hip_roll_joint
  hip_yaw: right_hip_yaw_joint
  knee: right_knee_joint
  ankle_pitch: right_ankle_pitch_joint
  ankle_roll: right_ankle_roll_joint
  foot: right_ankle_roll_link
  sole_geom: ''
  sole_box: [0.22, 0.08, 0.02]
  sole_box_pos: [0.03, 0, -0.0368]
servos:  # first match wins; torque_limit 0: the URDF's effort (Unitree's limits)
  - {match: hip_, kp: 6000, kv: 60, torque_limit: 0, damping: 1, armature: 0.1}
  - {match: knee, kp: 6000, kv: 60, torque_limit: 0, damping: 1, armature: 0.1}
  - {match: ankle_, kp: 6000, kv: 60, torque_limit: 0, damping: 1, armature: 0.1}
  - {match: torso, kp: 3000, kv: 100, torque_limit: 0, damping: 1, armature: 0.1}
  - {match: '', kp: 200, kv: 5, torque_limit: 0, damping: 1, armature: 0.1}
posture: []
knee_bend: 0.6
