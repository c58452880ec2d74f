director_add_test(fob_driver
  SOURCES codec_test.cpp session_pair_test.cpp
  DEPENDS director::fob_driver director::fob_emulator director::link)
