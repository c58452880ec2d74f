director_add_test(scenario_file
  SOURCES scenario_file_test.cpp report_test.cpp assertions_test.cpp
  DEPENDS director::scenario nlohmann_json::nlohmann_json)
