# The default bench run (`make bench`, `director bench`): the interaction of
# thesis 1.3 on the full rig of the thesis — four birds on one port, two
# CyberGloves at 85 Hz, the ISCAN eye tracker at 60 Hz — all emulated.
#   "fly"                               → fly 30 0.5 0.5 0.5 0.5
#   "fly like this" with finger flaps   → bounce 40 1 ... + control 5 wings finger
#                                          (4 Hz flaps: a bounce every 2 beats, in step, 5.4)
#   "fly like this" with arm flaps      → bounce 30 ... + control 6 wings shoulder
name: default
description: thesis 1.3 on the full four-bird, two-glove, eye-tracker rig
rig: rig-thesis.yaml
motion: motion/thesis-1.3.yaml
transcript: bee/thesis-1.3.transcript
duration_s: 40
seed: 1
assertions:
  - rate: {tolerance: 0.02}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 40}
  - angles: {max_error_deg: 8, dofs: [right.shoulder.elevation, left.shoulder.elevation, right.elbow.flex]}
  - segment: {pair: finger, start: [9, 12], min_length_s: 3}
  - segment: {pair: shoulder, start: [24, 27], min_length_s: 3}
  - command: {send: "fly 30 0.5 0.5 0.5 0.5", within: [2.4, 3.5]}
  - command: {send: "control * wings finger", within: [10.5, 17]}
  - command: {send: "control * wings shoulder", within: [25.7, 32]}
  # Numbers the controller derives from a gesture are `*` (any one word):
  # the finger bounce's repeat (n x the example's cycles, 40 in virtual
  # time), the arm flaps' bounce and both controls' repeats (the segment's
  # seconds). A wall-clock segment's edges depend on timing; the virtual
  # run's exact numbers are in golden/default.golden.
  - commands:
      - fly 30 0.5 0.5 0.5 0.5
      - bounce * 1 0.5 0.5 0.5
      - control * wings finger
      - bounce * * 0.5 0.5 0.5
      - control * wings shoulder
  - line-budget: {expect: ok}
