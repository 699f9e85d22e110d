# The controller settings derived from model.xml by `cpwalk robot import`: a
# scenario's `controller:` section (docs/porting.md, "Derived settings"). tau = 1/omega = 0.2375 s,
# leg reach at the standing hip height = 0.1094 m (leg 0.51 m, hip at 0.4982 m).
controller:
  sampling_time: 0.04  # s, T = tau/6 rounded to 10 ms
  step_duration: 0.64  # s, T_sp = 2.7 tau rounded to a multiple of T
  step_bounds:
    max_forward: 0.15  # m, 2/3 of the stride reach (2 x reach)
    max_backward: 0.15  # m, same as forward
    min_width: 0.155  # m, the standing foot separation + 5 mm
    max_width: 0.2  # m, foot separation + 0.45 reach (rounded to 5 mm)
    max_turn: 0.55  # rad, 0.4 x the hip yaw range, at most 0.55
  velocity_limits:
    vy: 0.03  # m/s, the default lowered to (max_width - min_width) / (2 T_sp)
