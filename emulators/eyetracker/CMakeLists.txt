#emulators / eyetracker : the emulated eye tracker(device model, sensor
#source interface, raw motion scripts), built on the driver's codecs.
director_add_library(eye_emulator SOURCES device.cpp raw_script.cpp faults.cpp
  DEPENDS director::eye_driver director::device)
