# The rig: drivers + emulators + body model composed (docs/rig.md). Sans-I/O
# except live/.
director_add_library(rig
  SOURCES rig_file.cpp subject_sources.cpp emulated_rig.cpp device_layer.cpp sim_rig.cpp
  DEPENDS director::body director::motion director::bms director::link director::fob_driver
          director::glove_driver director::eye_driver director::fob_emulator
          director::glove_emulator director::eye_emulator yaml-cpp)

add_subdirectory(live)
