# core/device/: the vocabulary every device shares (session state, counters,
# events, the start/stop contract) and the one fault model.
director_add_library(device
  SOURCES vocabulary.cpp stream_loss.cpp faults.cpp fault_schedule.cpp
  DEPENDS director::core)
