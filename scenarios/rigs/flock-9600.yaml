# Too many birds for the baud: four birds at 100 Hz in group mode need
# 4 × 13 bytes × 100 Hz = 5200 bytes/s; 9600 baud carries 960.
name: flock-9600
flock: {links: [emulator], baud: 9600, birds: 4, rate_hz: 100}
