# Overrides at every nesting level, a hexagonal sole, sustained forces and noise.
name: nested
duration: 4.0
start_stepping: 0.4
commands:
  - {t: 0.0, vx: 0.05, vy: -0.02, wz: 0.1}
  - {t: 2.0, vx: 0.0, vy: 0.0, wz: 0.0}
pushes:
  - {t: 1.5, impulse: [2, -1, 0], duration: 0}
forces:
  - {t: 0.5, duration: 0.3, target: com, force: [10, 0, 0], torque: [0, 0, 0]}
  - {t: 1.0, duration: 0.2, target: hands, force: [0, -5, 0], torque: [0, 0, 1]}
controller:
  steps_in_horizon: 5
  weights: {cp_tracking: 2.0, zmp_variation: 0.1}
  step_bounds: {max_forward: 0.12, max_turn: 0.4}
  velocity_limits: {vx: 0.15, vy: 0.03, wz: 0.2}
  qp: {max_iterations: 50, time_limit: 0.001, warm_start: false}
robot:
  name: hexapod-sole
  mass: 30.0
  sole_polygon: [[0.08, -0.02], [0.08, 0.02], [0.0, 0.036], [-0.08, 0.02], [-0.08, -0.02], [0.0, -0.036]]
lipm:
  time_step: 0.002
  noise_com_velocity: 0.01
  delay_cycles: 1
  seed: 42
mujoco:
  model: ""
  push_body: "chest"
