# The director program end to end (ring 4): the thesis 1.3 interaction from
# a transcript file and synthetic gestures to the exact bee commands.
add_test(NAME DirectorDirect.ThesisInteraction
  COMMAND director direct --transcript ${PROJECT_SOURCE_DIR}/scenarios/bee/thesis-1.3.transcript
          --gesture finger@10+4 --gesture shoulder@25+4.5)
set_tests_properties(DirectorDirect.ThesisInteraction PROPERTIES
  LABELS scenario
  PASS_REGULAR_EXPRESSION "\"sent\":\\[\"fly 30 0.5 0.5 0.5 0.5\"\\].*\"pair\":\"finger\".*\"sent\":\\[\"bounce 30 0.5 0.5 0.5 0.5\",\"control 5 wings finger\"\\].*\"pair\":\"shoulder\".*\"control 6 wings shoulder\"")
add_test(NAME DirectorDirect.BadGestureIsUsageError
  COMMAND director direct --transcript ${PROJECT_SOURCE_DIR}/scenarios/bee/thesis-1.3.transcript --gesture knee@1+2)
set_tests_properties(DirectorDirect.BadGestureIsUsageError PROPERTIES LABELS scenario WILL_FAIL TRUE)

# `director glove read` / `director eye read` against their emulators over a
# pty, as a user brings a device up by hand (README "Plugging in a real device").
add_test(NAME DirectorReadCli.GloveReadsTheEmulatedGlove
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/driver_read_cli_test.sh $<TARGET_FILE:director> glove
          "^[0-9.]+ glove right #[0-9]+ raw( [0-9]+){18} device_s" --hand right --duration 1.5)
add_test(NAME DirectorReadCli.EyeReadsTheEmulatedTracker
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/driver_read_cli_test.sh $<TARGET_FILE:director> eye
          "^[0-9.]+ eye #[0-9]+ (pupil_px|LOSS-OF-TRACK)" --duration 1.5)
# The same when the link goes away mid-read: exit 1 with the reason, at once.
add_test(NAME DirectorReadCli.FlockReadEndsWithTheReasonWhenTheLinkHangsUp
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/driver_hangup_cli_test.sh $<TARGET_FILE:director> flock
          "^[0-9.]+ bird ")
add_test(NAME DirectorReadCli.GloveReadEndsWithTheReasonWhenTheLinkHangsUp
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/driver_hangup_cli_test.sh $<TARGET_FILE:director> glove
          "^[0-9.]+ glove right #" --hand right)
add_test(NAME DirectorReadCli.EyeReadEndsWithTheReasonWhenTheLinkHangsUp
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/driver_hangup_cli_test.sh $<TARGET_FILE:director> eye
          "^[0-9.]+ eye #")
set_tests_properties(DirectorReadCli.GloveReadsTheEmulatedGlove DirectorReadCli.EyeReadsTheEmulatedTracker
  DirectorReadCli.FlockReadEndsWithTheReasonWhenTheLinkHangsUp
  DirectorReadCli.GloveReadEndsWithTheReasonWhenTheLinkHangsUp
  DirectorReadCli.EyeReadEndsWithTheReasonWhenTheLinkHangsUp
  PROPERTIES LABELS realtime RESOURCE_LOCK realtime TIMEOUT 30)

# Every command that reads a file, by the exit-status rule (README "Exit
# status"): directories, missing, oversized and endless files, repeated YAML
# keys, damaged recordings and captures. About 40 short director runs.
director_add_test(cli_files
  SOURCES cli_files_test.cpp
  DEPENDS director::server director::io)
add_dependencies(test_cli_files director)
target_compile_definitions(test_cli_files PRIVATE DIRECTOR_BINARY="$<TARGET_FILE:director>"
                           DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
