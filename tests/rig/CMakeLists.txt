director_add_test(rig
  SOURCES rig_file_test.cpp sim_rig_test.cpp calibration_test.cpp recorded_motion_test.cpp
          calibration_session_test.cpp features_test.cpp
  DEPENDS director::rig director::controller)
target_compile_definitions(test_rig PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Ring 4: `director serve --emulate` as a user runs it, read by `director client`.
# serve_abuse_test.cpp: the same server under floods and churn (about 8 s and 5 s).
director_add_test(rig_realtime
  SOURCES serve_cli_test.cpp serve_abuse_test.cpp
  DEPENDS director::rig director::server nlohmann_json::nlohmann_json
  LABELS realtime
  PROGRAM
  RATE_CASES ServeAbuse.DevicesAndAStreamClientKeepTheirRatesUnderFloodsAndChurn)
target_compile_definitions(test_rig_realtime PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Ring 3: the live rig end to end over ptys (an adapter unplugged and back).
director_add_test(rig_live_realtime
  SOURCES live_reconnect_test.cpp
  DEPENDS director::rig_live director::glove_emulator
  LABELS realtime)
