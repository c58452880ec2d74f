# Every Flock of Birds fault, device-made and on the line, each recovered from.
description: the flock's faults (silence, lost phasing byte, garbage, reset; line drop, stall)
rig: rigs/flock-alone.yaml
duration_s: 14
seed: 11
faults:
  - {at: 1, device: flock, kind: silence, for: 1.0}
  - {at: 4, device: flock, kind: lost-byte}
  - {at: 5, device: flock, kind: garbage, count: 20}
  - {at: 6, link: flock, kind: drop, count: 5}
  - {at: 7, link: flock, kind: stall, for: 0.3}
  - {at: 8, link: flock, kind: flip}
  - {at: 9, device: flock, kind: reset}
assertions:
  # A stalled line makes the driver's watchdog reset the flock (power-up
  # sequence, §1.5): about 3.2 s until samples flow again.
  - recovery: {max_s: 4}
  - loss:
