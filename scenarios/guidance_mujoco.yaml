# Guidance by a person on the full robot (the paper's Sec. III-B, Figs. 6-7, with `--sim mujoco`),
# command zero, the ZMP compensator's loop closed after 4 s; a sustained pull on both hands
# forward, then sideways left and right, then torques about the vertical axis anticlockwise and
# clockwise. Forces in the world frame (N, N*m).
# The compensator feels a force F at the hands (0.59 m high, z_c 0.56 m) as F h/z_c, 1.05 F,
# the contact CoP minus the ZMP that explains the estimated CP motion, averaged over a stride
# (average_time 1.28 s, 2 T_sp). The lag is slower than the default (rate 2 1/s, gain 0.1: the
# same DC gain 0.05 (m/s)/N) and the yaw gain higher (DC gain 0.2 (rad/s)/(N*m)).
# Measured (docs/interaction.md): 1.5 N -> 0.074 m/s feedback, 0.8 N -> 0.023 m/s,
# 0.4 N*m -> 0.059 rad/s.
# Smaller than guidance.yaml (2.5 N, 0.6 N, 1.2 N*m, for the ideal robot) because, measured on
# the full robot: with these settings, after the 2.5 N pull (walked at 0.127 m/s) it fell at
# 26.4 s, at the end of the 0.6 N sideways pull; with the default lag and yaw gain, 1.2, 0.8 and
# 0.6 N*m twisted it (feet and servos) and it fell at or within 1.5 s after the end of the first
# torque, and 0.4 N*m (0.02 rad/s) fell 1.2 s after the end of the second torque.
name: guidance_mujoco
duration: 60.0
compensator:
  enabled: true
  enable_time: 4.0
  average_time: 1.28
  rate: 2.0
  gain: 0.1
  yaw_gain: 2.0
forces:
  - {t: 6.0, duration: 10.0, target: hands, force: [1.5, 0.0, 0.0]}
  - {t: 20.0, duration: 6.0, target: hands, force: [0.0, 1.0, 0.0]}
  - {t: 29.0, duration: 6.0, target: hands, force: [0.0, -1.0, 0.0]}
  - {t: 38.0, duration: 7.0, target: hands, torque: [0.0, 0.0, 0.4]}
  - {t: 48.0, duration: 7.0, target: hands, torque: [0.0, 0.0, -0.4]}
