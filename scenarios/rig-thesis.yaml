# The thesis rig (Bers 1995, Figure 3.3), every device a built-in emulator:
#   director serve --rig scenarios/rig-thesis.yaml --listen 127.0.0.1:7000
# Format: docs/rig.md.
name: thesis
body:                          # docs/body-model.md § Rig files
  transmitter:
    position_cm: [0, 0, 0]     # the cube in the world frame (X to the screen, Y left, Z up)
    rotation_deg: [0, 0, 0]
    full_scale_inch: 72        # flock spec §5.1
    hemisphere: aft            # the subject stands behind the cube (§5.5)
  standing_cm: [60, 0, 0]
  birds:                       # FBB addresses 1..4 on the master's port (Figure 3.3 a-d)
    - {unit: 1, site: neck.base, offset_cm: [-8, 0, -3], rotation_deg: [0, 0, 0]}
    - {unit: 2, site: left.cuff, offset_cm: [3, 0, -4], rotation_deg: [0, 0, 0]}
    - {unit: 3, site: right.cuff, offset_cm: [3, 0, -4], rotation_deg: [0, 0, 0]}
    - {unit: 4, site: head.band, offset_cm: [-8, 0, -5], rotation_deg: [0, 0, 0]}
flock:
  link: emulator               # all four birds through the master (group mode)
  baud: 115200
  birds: 4
  rate_hz: 100                 # measurement rate (CHANGE 7 at start)
  format: position-angles
gloves:
  - {side: left, link: emulator, baud: 115200, sensors: 18, rate_hz: 85}
  - {side: right, link: emulator, baud: 115200, sensors: 18, rate_hz: 85}
eye:
  link: emulator
  protocol: iscan
  rate_hz: 60
# model_update: {mode: fixed, hz: 100}  # the thesis's update cycle (3.2.2 f); default: on each sample
# stale_after_ms: 100          # parts stale after this long without data (default: 3 periods + 1 update, >= 100 ms)
# watchdog_ms: 500             # every driver's watchdog (default: each driver's own)
filters: {birds: latest, gloves: latest, eye: latest}  # average needs the fixed cycle
