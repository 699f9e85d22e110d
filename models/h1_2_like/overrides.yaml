# h1_2_like's per-robot overrides, merged after controller.yaml (docs/porting.md §6; why:
# models/h1_2_like/README.md). scenario_for_robot() scales the scenario's velocity limits to this
# robot's step bounds (vy 0.035 → 0.104 m/s) but for the ones set here, which it keeps.
controller:
  velocity_limits:
    # m/s, scaled 0.62 (0.22 x 0.66 / 0.234): walk_forward at 0.62 falls at 6.0 s, 0.60 at 11.1 s;
    # 0.50 and 0.55 walk 60 s tracked within 0.02 m/s, and 0.5 is the fast walking campaign's.
    vx: 0.5
  step_duration: 0.5      # derived 0.8: with 0.8 s it falls stepping in place (wide stance)
  step_bounds:
    # m, default 0.015: this robot's swing sole trails its reference (up to 4 cm towards the
    # stance sole), so its true soles come 1.35 cm closer than the planned margin (0.098 m stance:
    # 0.015 -> 0.00, 0.03 -> 1.66, 0.04 -> 2.64 cm; README.md). 1 cm + 1.35 + slack. Binds only in
    # stances narrower than 0.128 m (keep-out, eq. 27a) or paths nearer than it (detour, eq. S2).
    sole_clearance: 0.03
