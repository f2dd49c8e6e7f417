# The server's tests. protocol_test needs no sockets; server_test runs a real server on an
# ephemeral loopback port in-process and talks to it with a real Beast WebSocket client (the one
# other Beast file of the project, heavy to compile: keep the client in it).
huddle_add_test(server_protocol_test SOURCES protocol_test.cpp LIBS huddle_server
                nlohmann_json::nlohmann_json)
huddle_add_test(server_test SOURCES server_test.cpp LIBS huddle_server nlohmann_json::nlohmann_json)
# The HTTP side against hostile clients; some tests run the real executable as a child process.
huddle_add_test(server_http_hardening_test SOURCES http_hardening_test.cpp LIBS huddle_server
                nlohmann_json::nlohmann_json)
if(TARGET huddle)
  add_dependencies(server_http_hardening_test huddle)
endif()
