# Flock of Birds device model: a whole flock on SimWire, a pty or TCP.
director_add_library(fob_emulator
  SOURCES faults.cpp flock_device.cpp unit_state.cpp measurement.cpp transmit.cpp dispatch.cpp
          parameters.cpp
  DEPENDS director::fob_driver director::device)
