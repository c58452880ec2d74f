# emulators/cyberglove/: the emulated CGIU and glove, on the driver's codec.
director_add_library(glove_emulator
  SOURCES device.cpp device_settings.cpp device_records.cpp raw_script.cpp faults.cpp
  DEPENDS director::glove_driver director::link director::device)
