# Push-recovery sweep of the h1_2_like model (docs/sweep.md; models/h1_2_like/README.md):
#   cpwalk sweep --sim mujoco --jobs 1 --out DIR models/h1_2_like/sweep.yaml   (from the source root)
# `scenario:` is models/h1_2_like/controller.yaml (the derived settings) with the model's two
# per-robot overrides (README.md "Overrides": step_duration 0.5 s, velocity_limits.vy 0.09 m/s);
# tests/mujoco/test_robot_h1_2_like.cpp checks that it stays so. The bound reads the robot.yaml
# next to the model.
directions: 8
phases: 6
push_step: 6           # 3.0-3.5 s with 0.5 s steps, a right-foot stance
scenario:
  start_stepping: 0.0
  mujoco:
    model: models/h1_2_like/h1_2_like.xml
  controller:
    sampling_time: 0.05
    step_duration: 0.5   # override (derived: 0.8)
    step_bounds: {max_forward: 0.33, max_backward: 0.33, min_width: 0.331, max_width: 0.435, max_turn: 0.17}
    velocity_limits: {vy: 0.09, wz: 0.21}   # vy: override (derived: the default 0.035)
