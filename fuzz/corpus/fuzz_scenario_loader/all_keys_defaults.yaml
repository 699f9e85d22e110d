name: "scenario"  # scenario name
duration: 10  # s
start_stepping: 0  # s, stepping starts at this time
commands: []
pushes: []
forces: []
controller:
  sampling_time: 0.04  # s, T
  step_duration: 0.64  # s, T_sp, a multiple of T
  steps_in_horizon: 4  # footsteps in the horizon, m
  weights:
    cp_tracking: 1.5  # gamma, CP tracking (eq. 23)
    com_velocity: 0.8  # beta, stride-averaged CoM velocity (eq. 7)
    zmp_variation: 0.2  # kappa, ZMP variation (eq. 23)
    yaw_rate: 1  # alpha_theta, yaw rate (eq. 7)
    yaw_rate_stride: 0.1  # stride-averaged yaw rate
    yaw_jerk: 1e-06  # kappa_theta, yaw jerk (eq. 23)
    foot_yaw: 1  # gamma_theta, trunk yaw vs footstep yaws (eq. 23)
  step_bounds:
    max_forward: 0.15  # m, l_x (eq. 26)
    max_backward: 0.15  # m (eq. 26)
    min_width: 0.155  # m, l_y,min (eq. 27)
    max_width: 0.2  # m, l_y0 (eq. 27)
    max_turn: 0.55  # rad, l_theta (eq. 28)
  velocity_limits:
    vx: 0.22  # m/s
    vy: 0.035  # m/s
    wz: 0.3  # rad/s
  cop_margin: 0.005  # m, ZMP kept inside the sole edges by this margin
  swing_apex: 0.028  # m, swing-foot apex height
  landing_freeze_time: 0.08  # s, landing pose frozen before touch-down
  swing_max_speed: 1.5  # m/s, re-planning reach of the swing foot
  standing_cp_gain: 2  # standing balance CP gain
  qp:
    max_iterations: 500  # active-set changes per solve
    time_limit: 0  # s of wall time per solve, 0 = none
    feasibility_tolerance: 1e-09  # accepted constraint violation
    warm_start: true  # start from the caller's working-set guess
    dependency_tolerance: 1e-12  # relative norm below which a new constraint counts as dependent
robot:
  name: "icub-like"  # robot name
  mass: 33.1  # kg, total mass
  com_height: 0.53  # m, constant CoM height z_c of the LIPM
  gravity: 9.81  # m/s^2
  sole_polygon: [[0.08, -0.036], [0.08, 0.036], [-0.08, 0.036], [-0.08, -0.036]]  # m, convex CCW vertices in the sole frame
  foot_separation: 0.15  # m, lateral distance between sole centres standing
lipm:
  time_step: 0.001  # s, integration step
  mass_scale: 1  # actual/model mass
  com_height_scale: 1  # actual/model CoM height
  noise_com_position: 0  # m, measurement noise std-dev
  noise_com_velocity: 0  # m/s, measurement noise std-dev
  noise_zmp: 0  # m, measurement noise std-dev
  delay_cycles: 0  # control cycles of measurement delay
  seed: 1  # noise seed
  fall_com_distance: 0.25  # m, CoM distance from support that is a fall
mujoco:
  model: ""  # MJCF model path, empty = the shipped iCub-like model
  robot: ""  # robot description YAML, empty = robot.yaml next to the model
  keyframe: "walk_ready"  # initial keyframe of the model
  ik_period: 0.005  # s, IK and joint setpoint period
  state_feedback_gain: 0.1  # share of the measured state fed back, 0-1
  yaw_feedback_gain: 0.1  # share of the measured yaw fed back, 0-1
  contact_threshold: 20  # N, foot contact normal-force threshold
  fall_pelvis_height: 0.35  # m, pelvis height below which the robot fell
  push_body: "chest"  # body receiving pushes and com forces
