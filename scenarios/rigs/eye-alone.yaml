# The ISCAN eye tracker alone, 60 Hz fields.
name: eye-alone
eye: {link: emulator, protocol: iscan, rate_hz: 60}
