# scenario/: whole bench runs from scenario files (issue 9): the file format,
# the assertions that judge a run, the reports, and the virtual and real-time
# runners that compose the rig (rig/) with the BMS client, segmenter, master
# controller and bee. Assertions here gate CI; benchmarks in bench/ never do.
director_add_library(scenario
  SOURCES scenario_file.cpp run_result.cpp report.cpp report_html.cpp assertions.cpp
          scenario_load.cpp observer.cpp director_wiring.cpp runner.cpp
  DEPENDS director::rig director::rig_live director::server director::io director::speech director::controller
          director::body director::motion director::link director::core
          nlohmann_json::nlohmann_json yaml-cpp)
