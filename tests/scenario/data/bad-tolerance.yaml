# A scenario with an error on line 6 (for the exit-status test).
rig: ../../../scenarios/rig-thesis.yaml
duration_s: 2
assertions:
  - loss:
  - rate: {tolerance: lots}
