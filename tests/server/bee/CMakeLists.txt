director_add_test(bee_service
  SOURCES bee_service_test.cpp
  DEPENDS director::bee_server director::core)
director_add_test(bee_server
  SOURCES bee_server_test.cpp
  DEPENDS director::bee_server director::io nlohmann_json::nlohmann_json
  LABELS realtime)
# `director bee` under abuse, its memory measured from /proc (about 10 s).
director_add_test(bee_memory
  SOURCES bee_memory_test.cpp
  DEPENDS director::core
  LABELS realtime
  PROGRAM)
# The TCP BeeLink against a `director bee --listen` process (issue 17).
director_add_test(bee_link
  SOURCES bee_link_test.cpp
  DEPENDS director::bee_link director::io nlohmann_json::nlohmann_json
  LABELS realtime
  PROGRAM)
