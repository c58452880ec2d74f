# Audio capture (ALSA, libasound2-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
# io/: the OS seam. Pty pairs, serial ports, TCP and RFC 2217 (its codec is
# core/link's), USB-serial discovery and hot-plug, files, the real-time
# runner, audio capture (ALSA). No device protocol knowledge lives here.
director_add_library(io
  SOURCES file.cpp runner.cpp termios.cpp paced_channel.cpp device_link.cpp pty.cpp tcp.cpp link_spec.cpp
          signals.cpp capture_file.cpp ports.cpp dir_watch.cpp port_watch.cpp line_reader.cpp
          serial_port.cpp rfc2217.cpp reopening_host_end.cpp asio_impl.cpp audio_capture.cpp
  DEPENDS director::capture director::link Boost::headers Threads::Threads util
  PRIVATE_DEPENDS spdlog::spdlog PkgConfig::ALSA)
# Asio is compiled once, in asio_impl.cpp; everything that links io sees
# only its headers (docs/performance.md, "Build time").
target_compile_definitions(director_io PUBLIC BOOST_ASIO_SEPARATE_COMPILATION)
