# The Flock of Birds alone: four birds through the master on one port (group mode).
name: flock-alone
flock: {links: [emulator], baud: 115200, birds: 4, rate_hz: 100}
