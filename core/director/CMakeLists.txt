# core/director/: the master controller (thesis 4.1, 4.2.3, chapter 5):
# utterances and segments in, body actions and bee commands out (issue 8).
director_add_library(controller
  SOURCES utterance.cpp recording.cpp grammar.cpp commands.cpp controller.cpp fusion.cpp
  DEPENDS director::bms director::creatures director::segment director::body director::core)
