# The full thesis rig in real time over ptys, briefly and with tolerances
# fit for a shared, noisy two-core machine (the realtime CTest):
#   director bench --realtime scenarios/realtime-full-rig.yaml
description: the whole rig over ptys for 5 s, loose tolerances
rig: rig-thesis.yaml
motion: flap-wrists
duration_s: 5
seed: 8
assertions:
  - rate: {tolerance: 0.1}
  - loss:
  - latency: {stage: end-to-end, p: 90, max_ms: 100}
  - angles: {max_error_deg: 20, dofs: [left.wrist.pitch, right.wrist.pitch]}
  - line-budget: {expect: ok}
