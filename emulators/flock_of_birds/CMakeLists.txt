# Flock of Birds device model: a whole flock on SimWire, a pty or TCP.
director_add_library(fob_emulator
  SOURCES faults.cpp flock_device.cpp
  DEPENDS director::fob_driver director::device)
