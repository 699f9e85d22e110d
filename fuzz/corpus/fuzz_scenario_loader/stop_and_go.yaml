# Walk, stop (step in place), walk again, sideways, stop.
name: stop_and_go
duration: 20.0
commands:
  - {t: 0.0, vx: 0.15, vy: 0.0, wz: 0.0}
  - {t: 5.0, vx: 0.0, vy: 0.0, wz: 0.0}
  - {t: 9.0, vx: 0.15, vy: 0.0, wz: 0.05}
  - {t: 13.0, vx: 0.0, vy: -0.03, wz: 0.0}
  - {t: 16.0, vx: 0.0, vy: 0.0, wz: 0.0}
