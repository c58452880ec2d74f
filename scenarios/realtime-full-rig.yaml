# The full thesis rig in real time over ptys, briefly and with tolerances
# fit for a shared, noisy two-core machine (the realtime CTest):
#   director bench --realtime scenarios/realtime-full-rig.yaml
description: the whole rig over ptys for 5 s, loose tolerances
rig: rig-thesis.yaml
motion: flap-wrists
duration_s: 5
seed: 8
# No loss check here: on a loaded machine a driver's watchdog may reset a
# device that stalled (docs/performance.md § End to end); virtual-time
# scenarios check loss exactly.
assertions:
  - rate: {tolerance: 0.3}
  - latency: {stage: end-to-end, p: 50, max_ms: 100}
  - angles: {max_error_deg: 30, dofs: [left.wrist.pitch, right.wrist.pitch]}
  - line-budget: {expect: ok}
