# huddle_physics: the Box2D world behind one door (PhysicsWorld), the league profiles, and the
# benchmark helpers. The only target that links Box2D; it stays PRIVATE so no other target sees
# its headers, and no public header here includes them.
add_library(huddle_physics STATIC
  profile.cpp
  physics_world.cpp
  raw_box2d_bench.cpp
  internal/box2d_bodies.cpp)
target_link_libraries(huddle_physics PUBLIC huddle_sim_common PRIVATE box2d::box2d huddle_warnings)
