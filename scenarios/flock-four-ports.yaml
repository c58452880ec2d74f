# The flock on four ports, one bird per RS-232 line (standalone addressing).
description: four birds, one port each
rig: rigs/flock-four-ports.yaml
motion: flap-arms
duration_s: 8
seed: 3
assertions:
  - rate: {tolerance: 0.01}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 30}
  - angles: {max_error_deg: 8, dofs: [left.shoulder.elevation, right.shoulder.elevation]}
  - line-budget: {expect: ok}
