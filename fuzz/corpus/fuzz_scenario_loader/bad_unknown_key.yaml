name: typo
controller:
  weights:
    cp_trackin: 1.0
