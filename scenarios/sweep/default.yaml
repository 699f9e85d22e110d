# Push-recovery sweep settings (docs/sweep.md): `cpwalk sweep [--sim lipm|mujoco] [--walking]
# --out DIR scenarios/sweep/default.yaml`. Every key is optional; these are the defaults.
# (A sweep file is not a scenario: it lives in this subfolder so that the scenario tests, which
# load every scenarios/*.yaml, do not read it.)
directions: 8          # push directions, evenly spaced CCW from 0 deg = world +x (forward)
phases: 6              # push times per single-support step, at (i + 0.5)/phases of the step
walking: false         # --walking: walk forward at walking_speed instead of stepping in place
walking_speed: 0.1     # m/s
push_step: 6           # the pushed step (0 = the double-support start step; 6: 3.84-4.48 s)
push_duration: 0.05    # s, the impulse is spread evenly over it
settle_time: 4.0       # s after the push that must pass without a fall
tolerance: 0.25        # N*s, bisection resolution
max_impulse: 64.0      # N*s, upper end of the bisection bracket
bound_steps: 8         # N of the capturability bound (the steps after the current one)
bound_min_step_time: -1  # s, free-timing bound's shortest step; -1: swing travel / swing_max_speed (0.2)
bound_max_step_time: -1  # s, its longest step; -1: lipm step_duration + controller.step_extension_max (0.88), mujoco none (10)
jobs: 2                # worker threads (--jobs)
scenario:              # the rest of every run: any scenario key (docs/scenarios.md) but
  start_stepping: 0.0  # duration, commands and pushes, which each cell sets
