name: f5
duration: 1.5
robot:
  com_height: 1e-8
