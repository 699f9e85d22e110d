# F9 (docs/robustness.md): a CoM velocity noise of 1e179 m/s (a mutated scenario) put the measured
# capture point 1e178 m away; the QP solved with data spanning hundreds of orders of magnitude
# and returned a ZMP reference of 1e161 m with status ok, and the summary's
# zmp_ref_max_outside_m was not finite. Fixed: a capture point farther from the feet than any
# step reaches is invalid input (the fallback ladder acts).
name: f9_huge_velocity_noise
duration: 1.5
start_stepping: 0.0
commands: [{t: 0, vx: 0.1, vy: 0, wz: 0}]
lipm: {noise_com_velocity: 1e179}
