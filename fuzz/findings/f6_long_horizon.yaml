name: f6
duration: 1.5
controller:
  sampling_time: 0.002
lipm:
  time_step: 0.0005
