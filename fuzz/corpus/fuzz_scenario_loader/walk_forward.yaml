# Walk forward at the fastest speed the velocity limits allow (0.22 m/s; the step bound
# 0.15 m per 0.64 s step allows 0.234 m/s).
name: walk_forward
duration: 20.0
commands:
  - {t: 0.0, vx: 0.22, vy: 0.0, wz: 0.0}
