# The one executable, `huddle`, with a thin main and one small file per subcommand.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(cli_sources)
  add_executable(huddle ${cli_sources})
  target_link_libraries(huddle PRIVATE huddle_compiler huddle_lsp huddle_match huddle_experiment
                                huddle_warnings)
  set_target_properties(huddle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # The source tree, where a build tree's huddle finds the viewer and the example playbooks
  # (install_paths.h); the version for --version and the man pages.
  target_compile_definitions(huddle PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            HUDDLE_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                            HUDDLE_VERSION="${PROJECT_VERSION}")
  # `huddle serve` (serve_command.cpp) calls the server library; the cli never includes Beast.
  if(TARGET huddle_server)
    target_link_libraries(huddle PRIVATE huddle_server)
  endif()
endif()
