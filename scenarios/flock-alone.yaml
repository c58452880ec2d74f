# The four-bird flock alone in group mode (one port): rate, loss, latency,
# and the arm angles against the script while the subject flaps the arms.
description: four birds through the master on one port, arms flapping
rig: rigs/flock-alone.yaml
motion: flap-arms
duration_s: 8
seed: 2
assertions:
  - rate: {tolerance: 0.01}
  - loss:
  - latency: {stage: wire, p: 99, max_ms: 1.5}
  - latency: {stage: end-to-end, p: 99, max_ms: 30}
  - angles: {max_error_deg: 8, dofs: [left.shoulder.elevation, right.shoulder.elevation, left.elbow.flex, right.elbow.flex]}
  - line-budget: {expect: ok}
