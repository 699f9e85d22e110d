# The walking push campaign at a robot's fastest speed (issue 18 §2, docs/sweep.md, "Walking push
# campaign"): walking_campaign_full.yaml with the speed criterion relative to the speed, 9 % of it
# as 0.02 m/s is of icub's 0.22 m/s. h1_2_like walks a 0.5 m/s command at 0.515-0.536 m/s
# unpushed (stride averages, today's defaults), outside 0.02 m/s but within 9 %.
#   cpwalk sweep --sim mujoco --robot h1_2_like --jobs 1 --out DIR scenarios/sweep/walking_campaign_fast.yaml
directions: 8
phases: 6
walking: true
walking_speed: 0.5     # m/s; --walking-speed overrides it (then scale speed_tolerance with it)
push_step: 6           # the pushed step, a right-foot stance (3.0-3.5 s with 0.5 s steps)
push_duration: 0.05    # s
settle_time: 4.0       # s after the push without a fall
recovery_time: 4.0     # s after the push by which the robot walks at the command again
speed_tolerance: 0.045 # m/s, on each of vx and vy of the stride average: 9 % of 0.5 m/s
tolerance: 0.5         # N*s, bisection resolution
max_impulse: 64.0      # N*s
scenario:
  start_stepping: 0.0
