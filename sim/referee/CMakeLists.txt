# huddle_referee: the rules of the game over the PhysicsWorld (clock, states, restarts,
# penalties, crashes, timeouts, the fault script). Sees the true state; knows no Box2D.
add_library(huddle_referee STATIC referee.cpp)
target_link_libraries(huddle_referee PUBLIC huddle_physics PRIVATE huddle_warnings)
