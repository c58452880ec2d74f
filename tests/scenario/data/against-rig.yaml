# For the --against-rig test: assertions with loose tolerances; the rig is
# replaced by the one given on the command line.
rig: ../../../scenarios/rigs/gloves-alone.yaml
duration_s: 3
assertions:
  - rate: {tolerance: 0.3}
  - loss:
  - latency: {stage: end-to-end, p: 50, max_ms: 200}
  - angles:
