director_add_test(eye_emulator
  SOURCES raw_script_test.cpp device_test.cpp pair_test.cpp
  DEPENDS director::eye_emulator)
