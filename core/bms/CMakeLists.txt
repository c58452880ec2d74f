# core/bms/: the Body Model Server protocol without I/O (issue 7): wire
# codec, value quantisation, the frame-source interface, the server and
# client sessions, the stream scheduling rule, body-data recordings.
director_add_library(bms
  SOURCES wire.cpp values.cpp frame_source.cpp pacer.cpp session.cpp client_session.cpp recording.cpp
          features.cpp
  DEPENDS director::body director::core)
