huddle_add_test(sim_referee_test SOURCES referee_test.cpp LIBS huddle_referee)
# The referee in a real match, read back from its log; its own executable because it plays the
# match (the compiler for the playbooks of plays/).
huddle_add_test(sim_referee_match_test SOURCES referee_match_test.cpp
  LIBS huddle_match huddle_compiler)
