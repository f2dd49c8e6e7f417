huddle_add_test(sim_match_test
  SOURCES match_log_test.cpp metrics_test.cpp match_test.cpp run_command_test.cpp
          run_command_json_test.cpp match_trace_test.cpp fault_script_test.cpp oscillation_test.cpp
          trial_test.cpp fault_words_test.cpp
  LIBS huddle_match huddle_compiler huddle_physics_bench nlohmann_json::nlohmann_json
  # The agents deciding on their own thread while physics steps, in-process and in `huddle run`.
  TSAN MatchDeterminismTest.TheAgentsThreadPlaysTheSameMatch
       RunCommandTest.PlaysTheDefaultMatchAndWritesItsLog
       TrialTest.TheSameTrialGivesTheSameLogOnOneThreadOrTwo)
# The command-line tests run the built executable.
if(TARGET huddle)
  add_dependencies(sim_match_test huddle)
endif()
# Weighted selection and adaptation in real matches, and the learnt-weights file.
huddle_add_test(sim_match_adaptation_test
  SOURCES adaptation_match_test.cpp weights_file_test.cpp
  LIBS huddle_match huddle_compiler)
