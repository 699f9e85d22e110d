# Turn in place at 0.1 rad/s for 20 s.
name: turn_in_place
duration: 20.0
commands:
  - {t: 0.0, vx: 0.0, vy: 0.0, wz: 0.10}
