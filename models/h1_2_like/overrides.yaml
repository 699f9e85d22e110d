# h1_2_like's per-robot overrides, merged after controller.yaml (docs/porting.md §6; why:
# models/h1_2_like/README.md).
controller:
  step_duration: 0.5      # derived 0.8: with 0.8 s it falls stepping in place (wide stance)
  velocity_limits:
    vy: 0.09              # default 0.035: Table I scaled to this robot asks 0.084 m/s
