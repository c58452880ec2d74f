# The CyberGlove's faults: unplugged and plugged back, garbage, a lost byte,
# a truncated record, silence, a reset, and bytes dropped on the line.
description: the gloves' faults, each recovered from
rig: rigs/gloves-alone.yaml
duration_s: 14
seed: 12
faults:
  - {at: 1, device: glove-left, kind: unplug, for: 1.0}
  - {at: 4, device: glove-right, kind: garbage, count: 12}
  - {at: 5, device: glove-right, kind: lost-byte, index: 3}
  - {at: 6, device: glove-right, kind: truncate, count: 5}
  - {at: 7, device: glove-left, kind: silence, for: 0.5}
  - {at: 9, link: glove-right, kind: drop, count: 4}
  - {at: 10, device: glove-left, kind: reset}
assertions:
  - recovery: {max_s: 3}
  - loss:
