# core/segment/: the gesture segmenter of thesis 3.4.2 / 4.2.1 (issue 8).
director_add_library(segment
  SOURCES attention.cpp segmenter.cpp synthetic.cpp features.cpp vertical.cpp
  DEPENDS director::body director::core)
