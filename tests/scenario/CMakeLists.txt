director_add_test(scenario_file
  SOURCES scenario_file_test.cpp report_test.cpp assertions_test.cpp
  DEPENDS director::scenario nlohmann_json::nlohmann_json)
director_add_test(scenario_runner
  SOURCES runner_test.cpp
  DEPENDS director::scenario nlohmann_json::nlohmann_json)
target_compile_definitions(test_scenario_runner PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The director program's tests carry the label `program` (the sanitizer
# preset builds no program and leaves them out: docs/conventions.md § Tests).
# Ring 4: every scenario of scenarios/ in virtual time, judged by its own
# assertions and compared with its golden file (scenarios/update-golden.sh
# regenerates them).
set(_scenarios ${PROJECT_SOURCE_DIR}/scenarios)
foreach(name default flock-alone flock-four-ports flock-line-budget gloves-alone eye-alone
             full-rig faults-flock faults-glove faults-eye)
  add_test(NAME Scenario.${name}
    COMMAND director bench --virtual -q --report ${CMAKE_CURRENT_BINARY_DIR}/reports/${name}
            --golden ${_scenarios}/golden ${_scenarios}/${name}.yaml)
  set_tests_properties(Scenario.${name} PROPERTIES LABELS "scenario;program")
endforeach()
# A bad scenario file: exit status 2 and the file, line and field at fault.
add_test(NAME Scenario.BadFileIsExit2
  COMMAND sh -c "out=$(\"$1\" bench --virtual -q \"$2\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -qF 'bad-tolerance.yaml: line 6, column 23: assertions[1].rate.tolerance: expected a number'"
          sh $<TARGET_FILE:director> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-tolerance.yaml)
set_tests_properties(Scenario.BadFileIsExit2 PROPERTIES LABELS "scenario;program")
# Real time over ptys, loose tolerances.
add_test(NAME ScenarioRealtime.full-rig
  COMMAND director bench --realtime -q --report ${CMAKE_CURRENT_BINARY_DIR}/reports/realtime-full-rig
          ${_scenarios}/realtime-full-rig.yaml)
set_tests_properties(ScenarioRealtime.full-rig PROPERTIES LABELS "scenario;realtime;program" TIMEOUT 60)
# --against-rig with `director emulate` processes standing in for real devices.
add_test(NAME ScenarioRealtime.AgainstRig
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/against_rig_test.sh $<TARGET_FILE:director>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/against-rig.yaml ${CMAKE_CURRENT_BINARY_DIR}/against-rig)
set_tests_properties(ScenarioRealtime.AgainstRig PROPERTIES LABELS "scenario;realtime;program" TIMEOUT 60)
