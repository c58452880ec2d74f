# Flock of Birds: the codec (both directions) and the host-side session.
director_add_library(fob_driver
  SOURCES protocol.cpp codec.cpp orientation.cpp sample.cpp session.cpp init_plans.cpp
  DEPENDS director::core director::link director::device)
