# Benchmarks, meant for the release preset (see each file's header for the command and targets).
find_package(benchmark REQUIRED)

# How long the compiler makes a coach wait: a 10 000-play playbook and every file in plays/.
add_executable(compile_bench compile_bench.cpp)
target_link_libraries(compile_bench PRIVATE huddle_compiler huddle_warnings benchmark::benchmark)
# The realistic playbooks are read from the source tree at start-up.
target_compile_definitions(compile_bench PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
