huddle_add_test(sim_coord_test
  SOURCES allocation_test.cpp play_selector_test.cpp play_based_test.cpp utility_based_test.cpp
          greedy_test.cpp coordinator_test.cpp team_change_test.cpp
  LIBS huddle_coord)
# Its own executable: it replaces the global operator new to count allocations.
huddle_add_test(sim_coord_allocation_test SOURCES steady_state_allocation_test.cpp
  LIBS huddle_coord)
# The coordinators on the real plays/ files; its own executable because it needs the compiler.
huddle_add_test(sim_coord_playbooks_test SOURCES playbooks_test.cpp LIBS huddle_coord huddle_compiler)
# Weighted selection and adaptation; its own executable because it compiles a playbook.
huddle_add_test(sim_coord_adaptation_test SOURCES adaptation_test.cpp
  LIBS huddle_coord huddle_compiler)
