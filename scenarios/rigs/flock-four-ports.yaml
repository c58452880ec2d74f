# The Flock of Birds on four ports: one RS-232 line per bird (flock spec §2.4).
name: flock-four-ports
flock: {links: [emulator, emulator, emulator, emulator], baud: 115200, birds: 4, rate_hz: 100}
