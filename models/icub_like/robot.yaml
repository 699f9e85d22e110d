# cpwalk RobotDescription of the MuJoCo model icub_like.xml (see README.md). Values are the
# model's own: mass = sum of body_mass; com_height = CoM height above the sole bottoms at the
# keyframe walk_ready; sole_polygon = the sole box (0.16 x 0.072 m) in the l_sole/r_sole site frame.
name: icub-like
mass: 33.1
com_height: 0.56
gravity: 9.81
sole_polygon: [[0.08, -0.036], [0.08, 0.036], [-0.08, 0.036], [-0.08, -0.036]]
foot_separation: 0.15
