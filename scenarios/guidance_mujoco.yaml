# Guidance by a person on the full robot (the paper's Sec. III-B, Figs. 6-7, with `--sim mujoco`):
# command zero, the ZMP compensator's loop closed after 4 s; a sustained pull on both hands
# forward, then sideways left and right, then torques about the vertical axis anticlockwise and
# clockwise. Forces in the world frame (N, N*m). The compensator feels a force at the hands as
# F h/z_c (h = 0.63 m, the hands' height: 1.18 F) from the contact CoP minus the ZMP that explains
# the estimated CP motion, averaged over a stride (average_time 1.28 s = 2 T_sp).
# Predicted steady states (dead-zone 0.02 subtracted): 1.5 N -> 0.069 m/s, 0.8 N -> 0.027 m/s,
# 0.4 N*m -> 0.06 rad/s with yaw_gain 2 (DC gain 0.2 (rad/s)/(N*m)).
# Smaller than guidance.yaml (2.5 N, 0.6 N, 1.2 N*m, ideal robot) because, measured: 2.5 N asks
# 0.127 m/s and the full robot walks it at about 0.16 m/s (it walks faster than commanded,
# docs/mujoco.md) and fell at 16.3 s when the pull ended; +-1.2, 0.8 and 0.6 N*m with the default
# yaw gain twisted it and it fell at or shortly after the end of the first torque. With 0.4 N*m
# and the default yaw gain (0.02 rad/s) it fell during the second torque; the higher yaw gain turns
# it with the torque before its servos and feet are twisted far (docs/interaction.md).
name: guidance_mujoco
duration: 60.0
compensator:
  enabled: true
  enable_time: 4.0
  average_time: 1.28
  yaw_gain: 2.0
forces:
  - {t: 6.0, duration: 10.0, target: hands, force: [1.5, 0.0, 0.0]}
  - {t: 20.0, duration: 6.0, target: hands, force: [0.0, 0.8, 0.0]}
  - {t: 29.0, duration: 6.0, target: hands, force: [0.0, -0.8, 0.0]}
  - {t: 38.0, duration: 7.0, target: hands, torque: [0.0, 0.0, 0.4]}
  - {t: 48.0, duration: 7.0, target: hands, torque: [0.0, 0.0, -0.4]}
