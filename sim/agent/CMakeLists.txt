# huddle_agent: one robot as an independent agent (observation + messages in, command + messages
# out): its belief (huddle_world), predicates (huddle_ir), coordinator (huddle_coord) and
# behaviours (huddle_behavior). Never the physics world, the referee or the true world view (a
# test checks the includes); huddle_net only for its Envelope template.
add_library(huddle_agent STATIC agent.cpp)
target_link_libraries(huddle_agent PUBLIC huddle_behavior huddle_world huddle_coord huddle_ir
                      huddle_net huddle_perception Eigen3::Eigen PRIVATE huddle_warnings)
