# Guidance by the hands (the paper's Sec. III-B with the arm admittance instead of the ZMP
# compensator): command zero; a person pulls both hands forward, then sideways left and right,
# then twists them anticlockwise and clockwise. Runs on both simulators: on the full robot the
# wrist force/torque sensors measure the pull (docs/interaction.md). With the default admittance
# (D = 3 N*s/m, yaw damping 3 N*m*s/rad, dead zones 0.02) the steady-state velocities are
# 0.3 N -> 0.08 m/s, 0.15 N -> 0.03 m/s, 0.3 N*m -> 0.08 rad/s.
name: guidance_hands
duration: 48.0
admittance:
  enabled: true
forces:
  - {t: 3.0, duration: 8.0, target: hands, force: [0.3, 0.0, 0.0]}
  - {t: 14.0, duration: 6.0, target: hands, force: [0.0, 0.12, 0.0]}
  - {t: 23.0, duration: 6.0, target: hands, force: [0.0, -0.12, 0.0]}
  - {t: 32.0, duration: 6.0, target: hands, torque: [0.0, 0.0, 0.3]}
  - {t: 41.0, duration: 6.0, target: hands, torque: [0.0, 0.0, -0.3]}
