director_add_test(server
  SOURCES server_test.cpp
  DEPENDS director::server
  LABELS realtime)
director_add_test(server_files
  SOURCES recording_file_test.cpp playback_test.cpp sample_format_test.cpp
  DEPENDS director::server)

# The MAT export read back by SciPy (python3-scipy), an independent reader.
director_add_test(mat_export
  SOURCES mat_export_test.cpp
  DEPENDS director::server nlohmann_json::nlohmann_json)
target_compile_definitions(test_mat_export PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
