director_add_test(fob_driver
  SOURCES codec_test.cpp
  DEPENDS director::fob_driver)
