# The full thesis rig at the thesis rates (birds 100 Hz, gloves 85 Hz, eye
# 60 Hz, model 100 Hz) with the subject flapping the wrists.
description: the whole rig at thesis rates, wrists flapping
rig: rig-thesis.yaml
motion: flap-wrists
duration_s: 10
seed: 7
assertions:
  - rate: {tolerance: 0.01}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 40}
  - latency: {stage: model, p: 99, max_ms: 30}
  - angles: {max_error_deg: 10}
  - line-budget: {expect: ok}
