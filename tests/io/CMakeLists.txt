# Ring 3: real ptys, sockets and the wall clock (label realtime; these run
# one at a time). The rest is pure parsing against fakes (label unit).
director_add_test(io_realtime
  SOURCES runner_test.cpp pty_test.cpp serial_port_test.cpp tcp_test.cpp socat_test.cpp
          rfc2217_test.cpp ser2net_test.cpp port_watch_test.cpp
          signals_test.cpp
  DEPENDS director::io
  LABELS realtime)
director_add_test(io
  SOURCES link_spec_test.cpp capture_file_test.cpp file_test.cpp ports_test.cpp
  DEPENDS director::io)
