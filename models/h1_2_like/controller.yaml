# The controller settings derived from model.xml by `cpwalk robot import`: a
# scenario's `controller:` section (docs/porting.md, "Derived settings"). tau = 1/omega = 0.3044 s,
# leg reach at the standing hip height = 0.2463 m (leg 0.8668 m, hip at 0.8311 m).
controller:
  sampling_time: 0.05  # s, T = tau/6 rounded to 10 ms
  step_duration: 0.8  # s, T_sp = 2.7 tau rounded to a multiple of T
  step_bounds:
    max_forward: 0.33  # m, 2/3 of the stride reach (2 x reach)
    max_backward: 0.33  # m, same as forward
    min_width: 0.331  # m, the standing foot separation + 5 mm
    max_width: 0.435  # m, foot separation + 0.45 reach (rounded to 5 mm)
    max_turn: 0.17  # rad, 0.4 x the hip yaw range, at most 0.55
  velocity_limits:
    wz: 0.21  # rad/s, the default lowered to max_turn / T_sp
