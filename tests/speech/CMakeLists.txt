# The recogniser on audio generated in the test (espeak-ng, sox), and the
# microphone path against an ALSA PCM that reads a file.
director_add_test(speech
  SOURCES recogniser_test.cpp session_test.cpp capture_test.cpp
  DEPENDS director::speech director::io director::controller director::segment director::core)
