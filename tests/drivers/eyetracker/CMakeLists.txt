director_add_test(eye_driver
  SOURCES iscan_codec_test.cpp asl_codec_test.cpp decoder_fuzz_test.cpp session_test.cpp
  DEPENDS director::eye_driver)
