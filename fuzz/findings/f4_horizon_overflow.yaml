name: f4
controller:
  step_duration: 1e300
  velocity_limits: {vx: 0, vy: 0, wz: 0}
