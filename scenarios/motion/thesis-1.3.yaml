# The subject's side of thesis 1.3 ("Example interaction with the BeeSystem"),
# timed to scenarios/bee/thesis-1.3.transcript:
#  - idle throughout;
#  - 7-8 s: the right hand comes up in front of the chest (the bee, observer
#    viewpoint) and stays there until 15.5 s;
#  - 9.8-14.6 s: its fingers flap at 4 Hz while "fly like this" is said (9.6-10.5 s);
#  - 25-29.5 s: both arms flap from the shoulders while it is said again (24.8-25.7 s).
# The hand is raised before the flapping so that the finger segment is the
# flapping alone (raising the arm is a short elbow burst the segmenter drops).
name: thesis-1.3
description: idle; right hand up 7-15.5 s, fingers flapping 9.8-14.6 s; arms flapping 25-29.5 s
gestures:
  - {name: idle}
  - {name: flap-arms, start: 25, duration: 4.5}
holds:
  - start: 7
    stop: 15.5
    ramp_in: 1.0
    ramp_out: 1.0
    pose:
      right.shoulder.elevation: 35
      right.shoulder.abduction: 15
      right.elbow.flex: 100
      right.elbow.twist: -60
      right.fore.mcp: 35
      right.middle.mcp: 35
      right.ring.mcp: 35
      right.pinkie.mcp: 35
      right.fore.pip: 10
      right.middle.pip: 10
      right.ring.pip: 10
      right.pinkie.pip: 10
periodic:
  - {channel: right.fore.mcp, frequency_hz: 4.0, amplitude: 30, start: 9.8, stop: 14.6, ramp_in: 0.3, ramp_out: 0.3}
  - {channel: right.middle.mcp, frequency_hz: 4.0, amplitude: 30, start: 9.8, stop: 14.6, ramp_in: 0.3, ramp_out: 0.3}
  - {channel: right.ring.mcp, frequency_hz: 4.0, amplitude: 30, start: 9.8, stop: 14.6, ramp_in: 0.3, ramp_out: 0.3}
  - {channel: right.pinkie.mcp, frequency_hz: 4.0, amplitude: 30, start: 9.8, stop: 14.6, ramp_in: 0.3, ramp_out: 0.3}
duration: 40
