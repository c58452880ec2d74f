director_add_test(fob_driver
  SOURCES codec_test.cpp session_pair_test.cpp
  DEPENDS director::fob_driver director::fob_emulator director::link)
# Ring 3: session and device model across a real pty in real time.
director_add_test(fob_realtime
  SOURCES realtime_test.cpp cli_test.cpp
  DEPENDS director::fob_driver director::fob_emulator director::io director::rig
  LABELS realtime
  PROGRAM  # the CLI test runs the director program as a user would
  RATE_CASES FobRealtime.FourBirdsInGroupModeOverAPtyForTenSeconds)
