# walk_forward's command on the full robot with the stabilizer on (docs/stabilizer.md, "Wired
# into the full robot"): the fused state estimate, half of the measured state fed back to the
# controller (without the stabilizer this falls), and the stabilizer's gains S2 (DCM tracking
# k_p = 3, foot CoP admittance, foot force difference control). The ideal robot ignores
# `stabilizer` and `mujoco`.
name: stabilizer_walk
duration: 20.0
commands:
  - {t: 0.0, vx: 0.22, vy: 0.0, wz: 0.0}
mujoco:
  state_feedback_gain: 0.5
  estimation:
    fused: true
stabilizer:
  enabled: true
  dcm_gain: 3.0
  ankle_admittance: 0.01
  force_difference_gain: 5.0e-5
