# server/: the Body Model Server and its client library (issue 7): the TCP
# server, the Body Model Client (stream, polled, data file), recordings on
# disk, playback of a recording as a frame source, sample formatting.
director_add_library(server
  SOURCES bms_server.cpp bms_client.cpp recording_file.cpp playback.cpp recorder.cpp sample_format.cpp
          mat_export.cpp
  DEPENDS director::bms director::io
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json PkgConfig::MATIO)

# server/bee/: the bee's command service on TCP (issue 8).
add_subdirectory(bee)

# server/viewer/: the web viewer's HTTP/WebSocket server and DataView (issue 17).
add_subdirectory(viewer)
