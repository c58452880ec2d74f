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
# Debian's interpreter: python3-scipy is installed for it (a python3 earlier on
# PATH, e.g. pyenv's, may not have SciPy).
find_program(DIRECTOR_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DIRECTOR_DEBIAN_PYTHON3)
  set(DIRECTOR_DEBIAN_PYTHON3 python3)
endif()
target_compile_definitions(test_mat_export PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DIRECTOR_PYTHON3="${DIRECTOR_DEBIAN_PYTHON3}")
