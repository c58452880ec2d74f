# drivers/cyberglove/: the CyberGlove (CGIU) codec and host session
# (spec: ../shared/specs/cyberglove.md). Pure: no OS I/O, no clock.
director_add_library(glove_driver
  SOURCES protocol.cpp codec.cpp host_decoder.cpp command_decoder.cpp session.cpp init_plan.cpp
  DEPENDS director::core director::link director::device)
