# huddle_physics: the Box2D world behind one door (PhysicsWorld), the league profiles, and the
# benchmark helpers. The only target that links Box2D; it stays PRIVATE so no other target sees
# its headers, and no public header here includes them.
add_library(huddle_physics STATIC
  profile.cpp
  physics_world.cpp
  internal/box2d_bodies.cpp)
target_link_libraries(huddle_physics PUBLIC huddle_sim_common PRIVATE box2d::box2d huddle_warnings)

# The benchmarks' baselines, out of the production libraries: the recorder of what a world does
# to its bodies (a BodyObserver) and the bare Box2D worlds that replay it or run a scripted drive.
add_library(huddle_physics_bench STATIC physics_recording.cpp raw_box2d_bench.cpp)
target_link_libraries(huddle_physics_bench
  PUBLIC huddle_physics PRIVATE box2d::box2d huddle_warnings)
