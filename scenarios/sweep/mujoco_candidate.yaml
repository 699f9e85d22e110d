# Push sweep of the full robot at issue 14's candidate default (docs/sweep.md, "The 8 × 6
# full-robot sweeps at the candidate default"): the sweep defaults of default.yaml with the
# candidate's controller / mujoco / stabilizer keys in the scenario section.
#   cpwalk sweep --sim mujoco --jobs 1 --out DIR scenarios/sweep/mujoco_candidate.yaml
#   cpwalk sweep --sim mujoco --jobs 1 --walking-speed 0.1 --out DIR scenarios/sweep/mujoco_candidate.yaml
# The stabilizer-off comparison: the same with `stabilizer: {enabled: false}`.
directions: 8
phases: 6
jobs: 1
scenario:
  start_stepping: 0.0
  controller: {contact_switch_window: 0.08, step_timing_adaptation: true, timing_search_active_constraints: 5}
  mujoco:
    state_feedback_gain: 1.0
    estimation: {fused: true, settle_speed: 0.02, trust_time: 0.04}
    accelerometer_from_step: true
    foot_wrench_period_mean: true
    push_trigger: {deviation_gain: 3.0, dead_zone: 0.003, initial_deviation: 0.01}
    swing_clearance_slope: 0.32
    swing_landing_speed: 0.1
    velocity_integral: {gain: 1.0, settle_time: 2.56}
  stabilizer: {enabled: true, dcm_gain: 3.0, ankle_admittance: 0.02}
