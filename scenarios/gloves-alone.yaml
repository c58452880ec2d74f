# Both CyberGloves alone at 85 Hz, the right hand flapping its fingers.
description: two 18-sensor gloves at 85 Hz, finger flaps
rig: rigs/gloves-alone.yaml
motion: flap-fingers
duration_s: 8
seed: 5
assertions:
  - rate: {tolerance: 0.01}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 30}
  - angles: {max_error_deg: 10, dofs: [right.fore.mcp, left.fore.mcp]}
  - line-budget: {expect: ok}
