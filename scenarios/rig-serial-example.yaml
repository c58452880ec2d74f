# An example rig for real hardware (adapt the paths to your machine; list the
# serial ports with `director ports`). Any link may instead be `emulator`,
# a TCP serial server (tcp:HOST:PORT), or the pty slave path that
# `director emulate flock|glove|eye` printed. Format: docs/rig.md.
name: lab-serial
body:
  transmitter:
    position_cm: [0, 0, 0]
    rotation_deg: [0, 0, 0]
    full_scale_inch: 72        # with erc: true this must be 144
    hemisphere: aft
  standing_cm: [60, 0, 0]
  birds:
    - {unit: 1, site: neck.base, offset_cm: [-8, 0, -3], rotation_deg: [0, 0, 0]}
    - {unit: 2, site: left.cuff, offset_cm: [3, 0, -4], rotation_deg: [0, 0, 0]}
    - {unit: 3, site: right.cuff, offset_cm: [3, 0, -4], rotation_deg: [0, 0, 0]}
    - {unit: 4, site: head.band, offset_cm: [-8, 0, -5], rotation_deg: [0, 0, 0]}
flock:
  # One cable on the master (group mode). For one cable per bird give
  # `links:` with one entry per unit in FBB address order instead.
  link: /dev/ttyUSB0
  baud: 115200                 # must match the birds' DIP switches (flock spec §1.3)
  birds: 4
  rate_hz: 100
  report_rate: 1
  format: position-angles      # or position-matrix, position-quaternion
gloves:
  - {side: left, link: /dev/ttyUSB1, baud: 115200, sensors: 18, rate_hz: 85}
  - {side: right, link: serial:/dev/ttyS0, baud: 115200, sensors: 18, rate_hz: 85}
eye:
  link: tcp:192.168.1.20:4001  # e.g. the tracker's port on a serial-to-Ethernet server
  protocol: iscan              # or asl (57600 baud by default)
  rate_hz: 60
# calibration: subject-alice.yaml   # from `director body calibrate`; relative to this file
