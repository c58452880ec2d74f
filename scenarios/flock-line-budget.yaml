# Too many birds for the baud: four birds at 100 Hz on one 9600-baud port.
# The line cannot carry the records; the bench detects and reports it (the
# line-budget check) and the delivered rate shows the shortfall.
description: four birds at 100 Hz on 9600 baud (line budget exceeded)
rig: rigs/flock-9600.yaml
duration_s: 5
seed: 4
assertions:
  - line-budget: {expect: exceeded}
