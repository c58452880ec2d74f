# The director program end to end (ring 4): the thesis 1.3 interaction from
# a transcript file and synthetic gestures to the exact bee commands.
add_test(NAME DirectorDirect.ThesisInteraction
  COMMAND director direct --transcript ${PROJECT_SOURCE_DIR}/scenarios/bee/thesis-1.3.transcript
          --gesture finger@10+4 --gesture shoulder@25+4.5)
set_tests_properties(DirectorDirect.ThesisInteraction PROPERTIES
  LABELS scenario
  PASS_REGULAR_EXPRESSION "\"sent\":\\[\"fly 30 0.5 0.5 0.5 0.5\"\\].*\"pair\":\"finger\".*\"sent\":\\[\"bounce 45 1 0.5 0.5 0.5\",\"control 5 wings finger\"\\].*\"pair\":\"shoulder\".*\"control 6 wings shoulder\"")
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

# `director direct --segmenter`: a segmenter file that keeps no gesture
# turns "fly like this" into a wait for a gesture (no control line), and a
# bad one is a usage error naming the line and field.
add_test(NAME DirectorDirect.SegmenterFileIsUsed
  COMMAND sh -c "out=$(\"$1\" direct --transcript \"$2\" --gesture finger@10+4 --segmenter \"$3\" --show-segmenter 2>&1) || exit 1; echo \"$out\"; echo \"$out\" | grep -q 'threshold: 100000' && ! echo \"$out\" | grep -q 'control 5 wings finger'"
          sh $<TARGET_FILE:director> ${PROJECT_SOURCE_DIR}/scenarios/bee/thesis-1.3.transcript
          ${CMAKE_CURRENT_SOURCE_DIR}/data/deaf.segmenter.yaml)
set_tests_properties(DirectorDirect.SegmenterFileIsUsed PROPERTIES LABELS scenario)
add_test(NAME DirectorDirect.BadSegmenterFileIsExit2
  COMMAND sh -c "out=$(\"$1\" direct --transcript \"$2\" --segmenter \"$3\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -qF 'bad.segmenter.yaml: line 3, column 31: weights.elbow: expected a number'"
          sh $<TARGET_FILE:director> ${PROJECT_SOURCE_DIR}/scenarios/bee/thesis-1.3.transcript
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad.segmenter.yaml)
set_tests_properties(DirectorDirect.BadSegmenterFileIsExit2 PROPERTIES LABELS scenario)
# `director live --segmenter` reads the same files through the same code
# (apps/director/segmenter_input.hpp); a bad one stops it before any device opens.
add_test(NAME DirectorLive.BadSegmenterFileIsExit2
  COMMAND sh -c "out=$(\"$1\" live --rig \"$2\" --emulate --segmenter \"$3\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -qF 'bad.segmenter.yaml: line 3, column 31: weights.elbow: expected a number' && ! echo \"$out\" | grep -q '^listening'"
          sh $<TARGET_FILE:director> ${PROJECT_SOURCE_DIR}/scenarios/rig-thesis.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad.segmenter.yaml)
set_tests_properties(DirectorLive.BadSegmenterFileIsExit2 PROPERTIES LABELS scenario)

# Every command that reads a file, by the exit-status rule (README "Exit
# status"): directories, missing, oversized and endless files, repeated YAML
# keys, damaged recordings and captures. About 40 short director runs.
director_add_test(cli_files
  SOURCES cli_files_test.cpp
  DEPENDS director::server director::io
  PROGRAM)
target_compile_definitions(test_cli_files PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Devices on another machine (docs/rig.md): the drivers and the bench reach
# emulated devices through ser2net (installed by ci/setup) and RFC 2217;
# the Flock through ser2net's own RFC 2217 client to `emulate flock --link
# rfc2217-server`, so its reset by RTS crosses the network.
add_test(NAME Ser2net.DriversReadThroughSer2net
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ser2net_test.sh $<TARGET_FILE:director> drivers
          ${CMAKE_CURRENT_BINARY_DIR}/ser2net-drivers)
add_test(NAME Ser2net.BenchAgainstARigBehindSer2net
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ser2net_test.sh $<TARGET_FILE:director> bench
          ${CMAKE_CURRENT_BINARY_DIR}/ser2net-bench ${PROJECT_SOURCE_DIR}/tests/scenario/data/against-rig.yaml)
set_tests_properties(Ser2net.DriversReadThroughSer2net Ser2net.BenchAgainstARigBehindSer2net
  PROPERTIES LABELS realtime RESOURCE_LOCK realtime TIMEOUT 60)

# `director calibrate body --emulate --virtual`: the scripted subject performs the poses.
add_test(NAME DirectorCalibrateCli.BodyOfAnEmulatedPerson
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_cli_test.sh $<TARGET_FILE:director>
          ${PROJECT_SOURCE_DIR}/scenarios/rig-thesis.yaml)
set_tests_properties(DirectorCalibrateCli.BodyOfAnEmulatedPerson PROPERTIES LABELS scenario TIMEOUT 60)
# `director emulate --replay`: a glove session captured by `glove read
# --capture` and played back to the same driver gives the same records.
add_test(NAME DirectorReplayCli.AGloveCaptureReplaysToTheSameRecords
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/capture_replay_cli_test.sh $<TARGET_FILE:director>)
set_tests_properties(DirectorReplayCli.AGloveCaptureReplaysToTheSameRecords
  PROPERTIES LABELS realtime RESOURCE_LOCK realtime TIMEOUT 60)
# `director client --level features` (thesis footnote 8) against `director
# serve --emulate`, live and on the session it recorded (about 10 s).
add_test(NAME DirectorClientCli.FeaturesLiveAndFromTheRecording
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/features_cli_test.sh $<TARGET_FILE:director>
          ${PROJECT_SOURCE_DIR}/scenarios/rig-thesis.yaml ${CMAKE_CURRENT_SOURCE_DIR}/data/look-and-nod.yaml)
set_tests_properties(DirectorClientCli.FeaturesLiveAndFromTheRecording
  PROPERTIES LABELS realtime RESOURCE_LOCK realtime TIMEOUT 60)
# `director calibrate glove|eye --emulate --virtual`: an emulated person whose
# glove sensor and eye differ from the nominal subject's, found by the procedure.
foreach(procedure glove eye)
  add_test(NAME DirectorCalibrateCli.${procedure}OfAnEmulatedPerson
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_devices_cli_test.sh $<TARGET_FILE:director>
            ${PROJECT_SOURCE_DIR}/scenarios/rig-thesis.yaml ${procedure})
  set_tests_properties(DirectorCalibrateCli.${procedure}OfAnEmulatedPerson PROPERTIES LABELS scenario TIMEOUT 60)
endforeach()

# `director listen --audio FILE` (JSON lines and text) and `--mic` through an
# ALSA PCM defined in a test-local configuration (the file plugin reading
# the test's audio), on speech espeak-ng and sox make in the test.
add_test(NAME DirectorListenCli.AudioFileAndAlsaMicrophone
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/listen_cli_test.sh $<TARGET_FILE:director>)
set_tests_properties(DirectorListenCli.AudioFileAndAlsaMicrophone PROPERTIES LABELS speech TIMEOUT 180)

# `director live --speech FILE` and `--mic` (the same ALSA file-plugin PCM):
# spoken "direct a bee" and "fly" reach the bee through the recogniser. The
# eye-only rig: the speech path, not the devices', is under test (~11 s).
add_test(NAME DirectorLiveCli.SpeechFromAFileAndAnAlsaMicrophone
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_speech_cli_test.sh $<TARGET_FILE:director>
          ${PROJECT_SOURCE_DIR}/scenarios/rigs/eye-alone.yaml)
set_tests_properties(DirectorLiveCli.SpeechFromAFileAndAnAlsaMicrophone PROPERTIES
  LABELS "speech;realtime" RESOURCE_LOCK realtime TIMEOUT 120)

# `director live` as a user runs it (ring 4, real time): the thesis 1.3
# interaction to a `director bee` process (a rate case: ~35 s of wall clock
# whose checks are the interaction's timing, left out of the sanitizer
# preset, which runs the same wiring in the sub-second stdin case), and lines
# typed on standard input.
director_add_test(director_live
  SOURCES live_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS realtime
  PROGRAM
  RATE_CASES "DirectorLive.Thesis13*"
  TIMEOUT 150)
target_include_directories(test_director_live PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_director_live PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every test here runs the director program: label `program` (the sanitizer
# preset builds no program and leaves them out: docs/conventions.md § Tests).
get_property(_program_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${_program_tests} APPEND PROPERTY LABELS program)
