# The viewer (issue 17): the frame stream and DataView's player in virtual
# time (unit); the HTTP/WebSocket server on loopback (realtime); the page in
# headless Chromium (browser).
director_add_test(viewer
  SOURCES stream_test.cpp dataview_test.cpp
  DEPENDS director::viewer director::motion nlohmann_json::nlohmann_json)

director_add_test(viewer_server
  SOURCES web_server_test.cpp
  DEPENDS director::viewer nlohmann_json::nlohmann_json
  LABELS realtime)
target_compile_definitions(test_viewer_server PRIVATE DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}")
add_dependencies(test_viewer_server director_web)

# The page in a real browser: Debian's chromium (ci/setup), driven over the
# DevTools protocol. Off in the sanitizer preset (DIRECTOR_BROWSER_TESTS):
# the page is the same there and its 60 Hz check is a timing check; the
# server code it drives runs under the sanitizers in test_viewer_server.
if(DIRECTOR_BROWSER_TESTS)
  director_add_test(viewer_browser
    SOURCES browser_test.cpp
    DEPENDS director::viewer director::motion nlohmann_json::nlohmann_json
    LABELS browser realtime
    TIMEOUT 240)
  add_dependencies(test_viewer_browser director director_web)
  target_compile_definitions(test_viewer_browser PRIVATE
    DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}"
    DIRECTOR_BINARY="$<TARGET_FILE:director>"
    DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DIRECTOR_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
endif()
