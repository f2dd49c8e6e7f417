huddle_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET huddle)
  add_dependencies(cli_test huddle)
endif()
