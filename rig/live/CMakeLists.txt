# The rig in real time: ptys, serial ports, the BMS server (`director serve`).
director_add_library(rig_live
  SOURCES live_rig.cpp
  DEPENDS director::rig director::io director::server)
