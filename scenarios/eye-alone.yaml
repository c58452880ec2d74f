# The ISCAN eye tracker alone at 60 Hz.
description: the eye tracker alone, 60 Hz fields
rig: rigs/eye-alone.yaml
duration_s: 8
seed: 6
assertions:
  - rate: {tolerance: 0.01}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 40}
  - line-budget: {expect: ok}
