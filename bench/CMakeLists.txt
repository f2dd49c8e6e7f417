# Benchmarks, meant for the release preset (see each file's header for the command and targets).
find_package(benchmark REQUIRED)

# How long the compiler makes a coach wait: a 10 000-play playbook and every file in plays/.
add_executable(compile_bench compile_bench.cpp)
target_link_libraries(compile_bench PRIVATE huddle_compiler huddle_warnings benchmark::benchmark)
# The realistic playbooks are read from the source tree at start-up.
target_compile_definitions(compile_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What a whole 2 x 10 minute match costs over raw Box2D stepping the same bodies (target 1.5x).
add_executable(match_bench match_bench.cpp)
target_link_libraries(match_bench PRIVATE huddle_match huddle_compiler huddle_physics_bench
                      huddle_warnings)
target_compile_definitions(match_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# How many viewers `huddle serve` holds at 30 Hz: frames/s, frame delay, memory, tick rate.
if(TARGET huddle_server)
  add_executable(load_bench load_bench.cpp)
  target_link_libraries(load_bench PRIVATE huddle_server huddle_warnings)
  target_compile_definitions(load_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# What the hardening issue's attacks do to one or more `huddle` executables, side by side: the
# viewer's frame rate, the server's memory and CPU, whether it survives. Runs them as children.
add_executable(attack_bench attack_bench.cpp)
target_link_libraries(attack_bench PRIVATE huddle_warnings Threads::Threads)
target_compile_definitions(attack_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# How long an editor waits for diagnostics after an edit: the real `huddle lsp` as a child,
# every playbook in plays/ (target under 50 ms).
add_executable(lsp_bench lsp_bench.cpp)
target_link_libraries(lsp_bench PRIVATE huddle_lsp huddle_warnings)
target_compile_definitions(lsp_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What `huddle experiment` costs over the same matches played bare, and its speed-up from one
# core to two (targets: under 5 %, at least 1.8x).
add_executable(experiment_bench experiment_bench.cpp)
target_link_libraries(experiment_bench PRIVATE huddle_experiment huddle_warnings)
target_compile_definitions(experiment_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
