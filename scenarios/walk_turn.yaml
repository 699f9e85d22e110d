# Walk 0.05 m/s forward while turning 0.2 rad/s for 60 s (issue 14): nearly two full turns, so the
# robot's yaw passes ±π. The full robot's estimator reports yaws wrapped to (−π, π]; the
# controller brings its input's yaws into its plan's branch of 2π (WalkingController::unwrap_yaws,
# docs/formulation.md "Yaw angles"). Before that, the stance foot's yaw jumped by 2π at the
# crossing and the orientation QP turned the robot back: it fell at 17.7 s.
name: walk_turn
duration: 60.0
commands:
  - {t: 0.0, vx: 0.05, vy: 0.0, wz: 0.2}
