director_add_test(core
  SOURCES scheduler_test.cpp time_test.cpp random_test.cpp bytes_test.cpp framing_test.cpp text_test.cpp
  DEPENDS director::core)
director_add_test(link
  SOURCES uart_test.cpp sim_wire_test.cpp faults_test.cpp line_settings_test.cpp telnet_test.cpp
          rfc2217_test.cpp
  DEPENDS director::link)
director_add_test(capture
  SOURCES capture_test.cpp
  DEPENDS director::capture)
director_add_test(body_vocabulary
  SOURCES body_vocabulary_test.cpp
  DEPENDS director::body)
