# The walking push campaign on the full robots (issue 18 §2, docs/sweep.md, "Walking push
# campaign"): walking_campaign.yaml with a coarser bisection to fit the time (0.5 N·s, 9 runs a
# cell) and a bracket up to 64 N·s (h1_2_like, 67 kg, survives more than 32 N·s stepping in place).
#   cpwalk sweep --sim mujoco --robot icub --jobs 1 --walking-speed 0.15 --out DIR scenarios/sweep/walking_campaign_full.yaml
directions: 8
phases: 6
walking: true
walking_speed: 0.15    # m/s; --walking-speed overrides it
push_step: 6           # the pushed step, a right-foot stance (3.84-4.48 s with 0.64 s steps)
push_duration: 0.05    # s
settle_time: 4.0       # s after the push without a fall
recovery_time: 4.0     # s after the push by which the robot walks at the command again
speed_tolerance: 0.02  # m/s, on each of vx and vy of the stride average
tolerance: 0.5         # N*s, bisection resolution (0.25 on the ideal robot)
max_impulse: 64.0      # N*s
scenario:
  start_stepping: 0.0
