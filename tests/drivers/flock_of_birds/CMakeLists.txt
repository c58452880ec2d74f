director_add_test(fob_driver
  SOURCES codec_test.cpp session_pair_test.cpp
  DEPENDS director::fob_driver director::fob_emulator director::link)
# Ring 3: session and device model across a real pty in real time.
director_add_test(fob_realtime
  SOURCES realtime_test.cpp
  DEPENDS director::fob_driver director::fob_emulator director::io
  LABELS realtime)
