# The paper's Table I velocity-tracking experiment (robot frame commands).
name: table1
duration: 20.0
commands:
  - {t: 0.0, vx: 0.06, vy: 0.03, wz: 0.0}
  - {t: 6.0, vx: 0.0, vy: 0.0, wz: -0.10}
  - {t: 14.0, vx: 0.05, vy: 0.0, wz: -0.05}
