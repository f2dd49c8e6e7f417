huddle_add_test(sim_behavior_test SOURCES behavior_test.cpp LIBS huddle_behavior huddle_physics)
# The behaviours in closed loop with the physics (no perception, no radio): a robot at the ball
# scores on every profile.
huddle_add_test(sim_behavior_physics_test SOURCES behavior_physics_test.cpp
  LIBS huddle_behavior huddle_physics)
