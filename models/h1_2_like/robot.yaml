# cpwalk RobotDescription, derived by `cpwalk robot import` from model.xml
# (docs/porting.md, "Derived settings").
name: h1_2-like
mass: 66.984  # kg, the sum of the model's body masses
com_height: 0.9091  # m, CoM above the soles at keyframe walk_ready (knee bent 0.6 rad; straight legs: 0.9399 m)
gravity: 9.81  # m/s^2, the model's gravity
sole_polygon: [[0.11, -0.04], [0.11, 0.04], [-0.11, 0.04], [-0.11, -0.04]]  # m, the l_sole_geom box's extent in the l_sole site frame (CCW)
foot_separation: 0.326  # m, lateral distance between the sole sites at walk_ready (hips and soles)
