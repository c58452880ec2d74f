# 60 s of the full thesis rig in real time over ptys, for the end-to-end
# latency per stage and rate fidelity figures of docs/performance.md:
#   build/bin/director bench --realtime bench/scenario/full-rig-60s.yaml --report build/reports/full-rig-60s
# The assertions are loose: this is a measurement, not a gate.
description: 60 s of the full rig over ptys (benchmark)
rig: ../../scenarios/rig-thesis.yaml
motion: flap-wrists
duration_s: 60
seed: 9
assertions:
  - rate: {tolerance: 0.05}
  - loss:
