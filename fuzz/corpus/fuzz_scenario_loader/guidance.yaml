# Guidance by a person (the paper's Sec. III-B, Figs. 6-7): command zero, the compensator's
# feedback loop closed after 4 s; a sustained pull on both hands forward, then pushes and pulls
# sideways, then torques about the vertical axis clockwise and anticlockwise. Forces in the world
# frame (N, N*m); with the default gains (DC gain 0.05 (m/s)/N, 0.1 (rad/s)/(N*m)) each
# is a slow walk (docs/interaction.md).
name: guidance
duration: 60.0
compensator:
  enabled: true
  enable_time: 4.0
forces:
  - {t: 6.0, duration: 10.0, target: hands, force: [2.5, 0.0, 0.0]}
  - {t: 20.0, duration: 6.0, target: hands, force: [0.0, 0.6, 0.0]}
  - {t: 29.0, duration: 6.0, target: hands, force: [0.0, -0.6, 0.0]}
  - {t: 38.0, duration: 7.0, target: hands, torque: [0.0, 0.0, 1.2]}
  - {t: 48.0, duration: 7.0, target: hands, torque: [0.0, 0.0, -1.2]}
