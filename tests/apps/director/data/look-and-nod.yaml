# tests/apps/director/features_cli_test.sh: the eye looks at three targets
# (5.0, 5.6, 6.2 s), then the head nods three times (6.8-8.8 s): late
# enough that every device of the emulated rig streams by then (the Flock
# takes about 2-3 s to come up, and EYE is stale until it does).
name: look-and-nod
keyframes:
  - {channel: eye.azimuth, interpolation: step, points: [[0, 0], [5.0, 10], [5.6, -6], [6.2, 4]]}
  - {channel: eye.elevation, interpolation: step, points: [[0, 0], [5.0, 5], [5.6, -3], [6.2, 0]]}
holds:
  - {start: 6.8, stop: 8.8, ramp_in: 0.3, ramp_out: 0.3, pose: {neck.elevation: -8}}
periodic:
  - {channel: neck.elevation, frequency_hz: 1.5, amplitude: 12, phase_deg: 90, start: 6.8, stop: 8.8, ramp_in: 0.3, ramp_out: 0.3}
