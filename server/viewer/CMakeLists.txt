# server/viewer/: the web viewer's HTTP/WebSocket server (Boost.Beast), the
# frame stream (docs/viewer-stream.md) and DataView's player (issue 17).
director_add_library(viewer
  SOURCES stream.cpp web_server.cpp viewer_server.cpp dataview.cpp live_feed.cpp
  DEPENDS director::server director::bee_link director::controller director::creatures director::segment
          director::body director::device director::io Boost::headers
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
