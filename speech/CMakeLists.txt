# speech/: the speech recogniser (issue 18): PocketSphinx from Debian
# (libpocketsphinx-dev, libsphinxbase-dev, pocketsphinx-en-us) decoding
# audio against the grammar made from the controller's command table.
# Its own target beside io/: it reads model files but captures no audio
# (io/ does) and knows no device.
find_package(PkgConfig REQUIRED)
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
# Debian's sphinxbase.pc names /usr/include/sphinxbase, which does not
# exist (the headers are under the multiarch directory): keep the paths
# that do.
set(director_pocketsphinx_includes)
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND director_pocketsphinx_includes "${dir}")
  endif()
endforeach()
add_library(director_pocketsphinx INTERFACE)
target_include_directories(director_pocketsphinx SYSTEM INTERFACE ${director_pocketsphinx_includes})
target_link_libraries(director_pocketsphinx INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})
director_add_library(speech
  SOURCES vocabulary.cpp recogniser.cpp audio.cpp live_speech.cpp
  DEPENDS director::controller director::core
  PRIVATE_DEPENDS director_pocketsphinx Threads::Threads)
