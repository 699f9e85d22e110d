# Guidance by a person on the full robot (the paper's Sec. III-B, Figs. 6-7, with `--sim mujoco`),
# command zero, the ZMP compensator's loop closed after 4 s; a sustained pull on both hands
# forward, then sideways left and right, then torques about the vertical axis anticlockwise and
# clockwise. Forces in the world frame (N, N*m).
# On the full robot the compensator feels the horizontal force the sole contacts do not explain of
# the estimated CoM's momentum change (Newton; a pull F on the hands reads F), averaged over a
# stride (average_time 1.28 s, 2 T_sp). The lag is slower than the default (rate 2 1/s, gain 0.1:
# the same DC gain 0.05 (m/s)/N) and the yaw gain higher (DC gain 0.2 (rad/s)/(N*m)).
# Measured (docs/interaction.md), feedback and stride-averaged robot speed against the steady state
# the gains predict for the felt force: 1.5 N -> 0.055 m/s feedback, walked +8 %; 1.0 N left and
# right -> 0.030 m/s, walked -7 % and -3 %; 0.4 N*m -> 0.055 rad/s, turned +21 % and -2 %.
# The sideways pull is 1.0 N so that its prediction (0.030 m/s) is well outside the dead-zone
# (0.02 m/s) and below the vy limit (0.035 m/s).
# Smaller than guidance.yaml (2.5 N, 0.6 N, 1.2 N*m, for the ideal robot) because, measured on
# the full robot with the earlier ZMP reading and undamped servos, those fell (at 26.4 s with these
# settings; with the default lag and yaw gain the torques fell). With the force reading and the
# damped servos guidance.yaml's forces with these settings are walked within 15 % too.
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
