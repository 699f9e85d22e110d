name: f4
controller:
  qp: {feasibility_tolerance: 1000}
