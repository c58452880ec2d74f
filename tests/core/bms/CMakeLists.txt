director_add_test(bms
  SOURCES wire_vectors_test.cpp wire_test.cpp values_test.cpp pacer_test.cpp session_test.cpp
          client_session_test.cpp recording_test.cpp
  DEPENDS director::bms)
# The protocol documents are the golden vectors' source (doc_vectors.hpp).
target_compile_definitions(test_bms PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
