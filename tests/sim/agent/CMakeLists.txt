# The agent's tests compile their playbooks (huddle_compiler) and, for the isolation invariant,
# run the real camera model on true worlds (huddle_perception): the test may see the truth, the
# agent may not. huddle_physics for the built-in profiles' figures (the agent itself is given
# them as plain specs).
huddle_add_test(sim_agent_test SOURCES agent_test.cpp isolation_test.cpp
  LIBS huddle_agent huddle_compiler huddle_perception huddle_physics)
