director_add_library(link
  SOURCES link.cpp uart.cpp faults.cpp sim_wire.cpp telnet.cpp rfc2217.cpp
  DEPENDS director::core)
