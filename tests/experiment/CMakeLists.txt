# The experiment library's tests: one source per file of experiment/ it tests; add a file to
# the list.
huddle_add_test(experiment_test
  SOURCES
    report_test.cpp
    stats_test.cpp
    summary_test.cpp
  LIBS huddle_experiment nlohmann_json::nlohmann_json)
