# Both CyberGloves, 18 sensors, 85 Hz, nothing else.
name: gloves-alone
gloves:
  - {side: left, link: emulator, sensors: 18, rate_hz: 85}
  - {side: right, link: emulator, sensors: 18, rate_hz: 85}
