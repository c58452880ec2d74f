director_add_library(capture
  SOURCES capture.cpp tap.cpp replay.cpp
  DEPENDS director::link)
