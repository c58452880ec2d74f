# The eye tracker's faults: a blink, garbage, a lost byte, a truncated
# record, silence, and a flipped bit on the line.
description: the eye tracker's faults, each recovered from
rig: rigs/eye-alone.yaml
duration_s: 12
seed: 13
faults:
  - {at: 1, device: eye, kind: blink, for: 0.2}
  - {at: 3, device: eye, kind: garbage, count: 7}
  - {at: 4, device: eye, kind: lost-byte}
  - {at: 5, device: eye, kind: truncate}
  - {at: 6, device: eye, kind: silence, for: 1.0}
  - {at: 9, link: eye, kind: flip}
assertions:
  - recovery: {max_s: 3}
  - loss:
