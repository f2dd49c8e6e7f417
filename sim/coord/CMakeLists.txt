# huddle_coord: the coordination schemes (play-based, utility-based, greedy) as pure per-agent
# logic. It reads the IR and its evaluator and nothing else: no physics, no network, no agents.
add_library(huddle_coord STATIC
  allocation.cpp coordinator.cpp greedy.cpp outcome_watch.cpp play_based.cpp play_selector.cpp
  play_weights.cpp utility_based.cpp)
target_link_libraries(huddle_coord PUBLIC huddle_ir huddle_sim_common PRIVATE huddle_warnings)
