# huddle_world: an agent's belief, built only from its Observations and teammates' reports.
# It uses perception's Observation type, never its TrueWorldView (a test checks the includes).
add_library(huddle_world STATIC ball_filter.cpp world_model.cpp)
target_link_libraries(huddle_world PUBLIC huddle_perception Eigen3::Eigen PRIVATE huddle_warnings)
