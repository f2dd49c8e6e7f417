huddle_add_test(sim_physics_test
  SOURCES profile_test.cpp physics_world_test.cpp determinism_test.cpp raw_box2d_bench_test.cpp
  LIBS huddle_physics huddle_physics_bench)
