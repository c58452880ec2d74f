director_add_test(fob_emulator
  SOURCES flock_device_test.cpp conformance_test.cpp
  DEPENDS director::fob_emulator director::link)
