# Walk forward at 0.30 m/s for 20 s (issue 14): shorter steps (T_sp 0.56 s) and 0.18 m step bounds
# allow 0.32 m/s. On the full robot with interpolated servo setpoints and no velocity lead, which
# keep the knees off their torque limits (docs/mujoco.md, "The servos' velocity lead"); with the
# default servos icub_like falls at 16.6 s.
name: walk_fast
duration: 20.0
commands:
  - {t: 0.0, vx: 0.30, vy: 0.0, wz: 0.0}
controller:
  step_duration: 0.56
  step_bounds: {max_forward: 0.18, max_backward: 0.18}
  velocity_limits: {vx: 0.30}
mujoco:
  servo_interpolation: true
  servo_velocity_lead: 0.0
