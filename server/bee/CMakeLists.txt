# server/bee/: the bee's command protocol over TCP (docs/bee-protocol.md):
# `director bee --listen HOST:PORT` (issue 8).
director_add_library(bee_server
  SOURCES bee_service.cpp bee_server.cpp
  DEPENDS director::creatures director::io Boost::headers)
# The controller's BeeLink to a `director bee` process over TCP, and that
# bee's frames for the viewer (issue 17).
director_add_library(bee_link
  SOURCES bee_link.cpp
  DEPENDS director::controller director::io Boost::headers)
