director_add_test(glove_emulator
  SOURCES device_test.cpp raw_script_test.cpp
  DEPENDS director::glove_emulator)
