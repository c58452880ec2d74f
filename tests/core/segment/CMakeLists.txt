director_add_test(segment
  SOURCES segmenter_test.cpp features_test.cpp
  DEPENDS director::segment director::core)
