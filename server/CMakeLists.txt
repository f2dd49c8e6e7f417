# huddle_server: `huddle serve`, the viewer's HTTP + WebSocket server around one match. The only
# code that includes Boost.Beast, which is heavy to compile: it stays in listener.cpp,
# http_session.cpp, routes.cpp and websocket_session.cpp (serve.cpp uses plain Asio). The only
# JSON of the server is protocol.cpp's.
add_library(huddle_server STATIC board.cpp coach.cpp connection_limits.cpp http_session.cpp hub.cpp
                                 listener.cpp log_file.cpp login_guard.cpp match_runner.cpp
                                 protocol.cpp routes.cpp serve.cpp websocket_session.cpp)
target_link_libraries(huddle_server
  PUBLIC huddle_match huddle_compiler Boost::headers OpenSSL::SSL Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json huddle_warnings)
# The viewer's files when neither --web-root nor $HUDDLE_WEB_ROOT names them.
set_source_files_properties(serve.cpp PROPERTIES COMPILE_DEFINITIONS
  HUDDLE_DEFAULT_WEB_ROOT="${PROJECT_SOURCE_DIR}/web")
