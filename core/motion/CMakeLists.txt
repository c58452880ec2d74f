# core/motion/: motion scripts, the built-in gestures and the forward model
# (posture → what each device reports) that the emulators' sensor sources
# use (issue 6). Parses script text handed to it; opens no files.
director_add_library(motion
  SOURCES script.cpp gestures.cpp forward_model.cpp scripted_subject.cpp recorded_motion.cpp
  DEPENDS director::bms director::body director::core yaml-cpp)
