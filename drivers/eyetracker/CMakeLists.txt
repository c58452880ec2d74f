# drivers/eyetracker: the eye tracker's codecs (ISCAN Raw Binary, ASL
# 12-byte records) and the host-side session. Spec: specs/eyetracker.md.
director_add_library(eye_driver
  SOURCES iscan.cpp asl.cpp sample.cpp session.cpp
  DEPENDS director::link director::device)
