# The shipped robots: one line each, the MuJoCo model's path relative to the data root (the
# source tree or PREFIX/share/cpwalk). The model's directory holds its robot.yaml and, for an
# imported robot, the derived controller.yaml and the robot's overrides.yaml
# (docs/robot_model.md, "Shipped robots"). The full-robot tests run over every line
# (tests/mujoco/test_shipped_robots.cpp), `cpwalk robot list` prints them, and `--robot NAME`
# of `cpwalk run` and `cpwalk sweep` selects one. Adding a robot is adding its line.
- models/icub_like/icub_like.xml
- models/icub/model.xml
- models/h1_2_like/h1_2_like.xml
