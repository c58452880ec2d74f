director_add_test(server
  SOURCES server_test.cpp
  DEPENDS director::server
  LABELS realtime)
director_add_test(server_files
  SOURCES recording_file_test.cpp playback_test.cpp sample_format_test.cpp
  DEPENDS director::server)
