# A short run for the command-line tests: walking while turning, with a push.
name: short_push
duration: 3.0
commands:
  - {t: 0, vx: 0.06, vy: 0.03, wz: -0.05}
pushes:
  - {t: 2.0, impulse: [5, 2, 0], duration: 0.05}
