director_add_test(eye_emulator
  SOURCES raw_script_test.cpp device_test.cpp pair_test.cpp
  DEPENDS director::eye_emulator)

# Ring 3: a real pty and the wall clock, and `director emulate eye` as a
# child process.
director_add_test(eye_realtime
  SOURCES realtime_test.cpp cli_test.cpp
  DEPENDS director::eye_emulator director::io
  LABELS realtime
  PROGRAM
  RATE_CASES EyeRealtime.IscanAt60HzForTenSecondsOverAPtyLosesNothing
             EyeRealtime.AslAt60HzForFiveSecondsOverAPtyLosesNothing)
