name: f4
controller:
  qp: {max_iterations: 2147483647}
