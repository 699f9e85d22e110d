name: f4
controller:
  weights: {yaw_rate_stride: 1e308}
