# huddle_behavior: the region-based behaviours, belief in, motion command out. It reads the IR's
# behaviour and region types, perception's Pose and the profile's plain specs; never the physics
# world, the referee or the network (a test checks the includes).
add_library(huddle_behavior STATIC behavior.cpp)
target_link_libraries(huddle_behavior PUBLIC huddle_ir huddle_perception Eigen3::Eigen
                      PRIVATE huddle_warnings)
