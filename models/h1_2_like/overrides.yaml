# h1_2_like's per-robot override, merged after controller.yaml (docs/porting.md §6; why:
# models/h1_2_like/README.md). The velocity limits need none: scenario_for_robot() scales the
# scenario's to this robot's step bounds (vy 0.035 → 0.104 m/s).
controller:
  step_duration: 0.5      # derived 0.8: with 0.8 s it falls stepping in place (wide stance)
