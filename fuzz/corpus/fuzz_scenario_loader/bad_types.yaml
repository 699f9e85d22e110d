name: [not, a, string]
duration: "10"
commands:
  - {t: 0, vx: abc}
controller: {steps_in_horizon: 4.5, qp: {warm_start: yes}}
lipm: {seed: -1}
