#!/usr/bin/python3
"""The smallest closed loop in Python (examples/minimal_loop.cpp): default settings, the walking
controller, the ideal LIPM robot. Walks forward at 0.1 m/s for 10 s and prints where the CoM ended.
"""
import sys

import cpwalk

settings = cpwalk.WalkingControllerSettings()  # paper's values (docs/formulation.md)
robot = cpwalk.RobotDescription()  # iCub-like: 33 kg, z_c = 0.53 m
controller = cpwalk.WalkingController(settings, robot)
robot_sim = cpwalk.LipmSimulator(robot, cpwalk.LipmSimSettings())
for k in range(250):
    state = robot_sim.measure()  # CoM, velocity, yaw, feet
    state.time = k * settings.sampling_time
    out = controller.step(state, [0.1, 0.0, 0.0])  # vx, vy (m/s), yaw rate (rad/s), robot frame
    robot_sim.advance(out, settings.sampling_time)  # applies out.zmp_ref, places the feet
s = robot_sim.state
print(f"CoM at ({s.com[0]:.3f}, {s.com[1]:.3f}) m after 10 s, {'fell' if s.fallen else 'walking'}")
sys.exit(1 if s.fallen or s.com[0] < 0.7 else 0)
