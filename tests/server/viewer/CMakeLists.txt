# The viewer (issue 17): the frame stream and DataView's player in virtual
# time (unit); the HTTP/WebSocket server on loopback (realtime); the page in
# headless Chromium (browser).
director_add_test(viewer
  SOURCES stream_test.cpp dataview_test.cpp analyzer_test.cpp
  DEPENDS director::viewer director::motion nlohmann_json::nlohmann_json)
# The analyzer's report copies the page's files from the built web root.
target_compile_definitions(test_viewer PRIVATE DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}")
add_dependencies(test_viewer director_web)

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
    PROGRAM
    TIMEOUT 240)
  add_dependencies(test_viewer_browser director_web)
  target_compile_definitions(test_viewer_browser PRIVATE
    DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}"
    DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DIRECTOR_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
endif()
if(DIRECTOR_BROWSER_TESTS)
  # The analyzer page: request and reply, no frame rate to hold, so not in
  # the one-at-a-time chain of real-time tests.
  director_add_test(analyzer_browser
    SOURCES analyzer_browser_test.cpp
    DEPENDS director::viewer nlohmann_json::nlohmann_json
    LABELS browser
    PROGRAM
    TIMEOUT 180)
  add_dependencies(test_analyzer_browser director_web)
  target_compile_definitions(test_analyzer_browser PRIVATE
    DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}"
    DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DIRECTOR_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
endif()
