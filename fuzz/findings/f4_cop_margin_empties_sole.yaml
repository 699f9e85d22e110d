name: f4
controller:
  cop_margin: 0.05
