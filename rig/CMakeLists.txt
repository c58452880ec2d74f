# The rig: drivers + emulators + body model composed (docs/rig.md). Sans-I/O
# except live/.
# One adapter file per device in devices/ (globbed: adding a device adds
# its file and its row in devices/table.cpp, nothing here).
file(GLOB rig_device_adapters CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/devices/*.cpp)
director_add_library(rig
  SOURCES rig_file.cpp device_adapter.cpp ${rig_device_adapters} emulated_rig.cpp
          device_layer.cpp sim_rig.cpp calibration_session.cpp
  DEPENDS director::body director::motion director::bms director::link director::fob_driver
          director::glove_driver director::eye_driver director::fob_emulator
          director::glove_emulator director::eye_emulator yaml-cpp)

add_subdirectory(live)
