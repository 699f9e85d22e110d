# Stepping in place; a left push of 3 N·s (world frame) in the
# middle of a single-support phase (single support starts at 0.64 s + k·0.64 s; 4.16 s is the
# middle of the 7th step), spread over 0.05 s.
name: push_left
duration: 10.0
commands:
  - {t: 0.0, vx: 0.0, vy: 0.0, wz: 0.0}
pushes:
  - {t: 4.135, impulse: [0, 3, 0.0], duration: 0.05}
