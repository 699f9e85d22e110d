# cpwalk RobotDescription, derived by `cpwalk robot import` from model.xml
# (docs/porting.md, "Derived settings").
name: icub
mass: 33.0617  # kg, the sum of the model's body masses
com_height: 0.5533  # m, CoM above the soles at keyframe walk_ready (knee bent 0.4708 rad; straight legs: 0.5631 m)
gravity: 9.81  # m/s^2, the model's gravity
sole_polygon: [[0.08, -0.036], [0.08, 0.036], [-0.08, 0.036], [-0.08, -0.036]]  # m, the l_sole_geom box's extent in the l_sole site frame (CCW)
foot_separation: 0.1503  # m, lateral distance between the sole sites at walk_ready (hips and soles)
