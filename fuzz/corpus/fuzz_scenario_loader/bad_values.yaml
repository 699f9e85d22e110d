name: values
duration: .inf
start_stepping: -1
commands:
  - {t: 2, vx: .nan}
  - {t: 1, vx: 0}
pushes:
  - {t: 1, impulse: [1e308, 0], duration: -0.1}
robot: {sole_polygon: [[0, 0], [1, 1], [0.5, 0.5]], com_height: 0}
