name: f6
duration: 1.5
lipm:
  time_step: 1e-9
