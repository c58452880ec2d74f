director_add_test(glove_codec
  SOURCES protocol_test.cpp codec_test.cpp decoder_fuzz_test.cpp
  DEPENDS director::glove_driver)
director_add_test(glove_session
  SOURCES session_test.cpp
  DEPENDS director::glove_driver director::glove_emulator)
