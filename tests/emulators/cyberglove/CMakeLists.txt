director_add_test(glove_emulator
  SOURCES device_test.cpp raw_script_test.cpp
  DEPENDS director::glove_emulator)
# The shipped scripts are read from the source tree, wherever the test runs.
target_compile_definitions(test_glove_emulator PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
