name: f4
robot:
  com_height: 2.2250738585072014e-308
