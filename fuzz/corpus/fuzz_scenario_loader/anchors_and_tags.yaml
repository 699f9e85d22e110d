name: &n anchors
duration: !!float 3
commands:
  - &c {t: 0, vx: 0.05, vy: 0, wz: 0}
  - *c
robot: {name: *n, gravity: 9.81}
