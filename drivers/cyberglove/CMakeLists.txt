# drivers/cyberglove/: the CyberGlove (CGIU) codec and host session
# (spec: ../shared/specs/cyberglove.md). Pure: no OS I/O, no clock.
director_add_library(glove_driver
  SOURCES protocol.cpp codec.cpp session.cpp
  DEPENDS director::core director::link director::device)
