director_add_test(rig
  SOURCES rig_file_test.cpp sim_rig_test.cpp
  DEPENDS director::rig)
target_compile_definitions(test_rig PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
