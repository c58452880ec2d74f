# core/: pure libraries. No sockets, files, threads or wall clock (see
# ARCHITECTURE.md); the before-stop hook greps for violations.

director_add_library(core
  SOURCES time.cpp status.cpp executor.cpp scheduler.cpp task_queue.cpp random.cpp bytes.cpp framing.cpp
          text.cpp)

add_subdirectory(link)
add_subdirectory(device)
add_subdirectory(capture)
add_subdirectory(body)
add_subdirectory(bms)
add_subdirectory(motion)
add_subdirectory(segment)
add_subdirectory(creatures)
add_subdirectory(director)
