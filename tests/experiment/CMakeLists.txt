# The experiment library's tests: one source per file of experiment/ it tests; add a file to
# the list.
huddle_add_test(experiment_test
  SOURCES
    ball_advancement_test.cpp
    experiment_file_test.cpp
    report_test.cpp
    stats_test.cpp
    summary_test.cpp
  LIBS huddle_experiment nlohmann_json::nlohmann_json)

# `huddle experiment` itself, as a child process: runs, shards, merges, interruptions.
huddle_add_test(experiment_command_test SLOW SOURCES experiment_command_test.cpp)
if(TARGET huddle)
  add_dependencies(experiment_command_test huddle)
endif()
