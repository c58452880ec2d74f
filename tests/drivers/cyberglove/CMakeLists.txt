director_add_test(glove_codec
  SOURCES protocol_test.cpp codec_test.cpp decoder_fuzz_test.cpp
  DEPENDS director::glove_driver)
director_add_test(glove_session
  SOURCES session_test.cpp capture_replay_test.cpp
  DEPENDS director::glove_driver director::glove_emulator director::capture)
# Ring 3: real ptys and the wall clock; also runs `director emulate glove`.
director_add_test(glove_realtime
  SOURCES realtime_test.cpp
  DEPENDS director::glove_driver director::glove_emulator director::io
  LABELS realtime
  RATE_CASES GloveRealtime.TwoGlovesAt85HzOverPtysFor10Seconds)
target_compile_definitions(test_glove_realtime PRIVATE DIRECTOR_BINARY="$<TARGET_FILE:director>")
add_dependencies(test_glove_realtime director)
