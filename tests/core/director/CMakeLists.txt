director_add_test(controller
  SOURCES scenario_test.cpp table41_test.cpp parts_test.cpp spotting_test.cpp
  DEPENDS director::controller director::creatures director::segment director::core nlohmann_json::nlohmann_json)
