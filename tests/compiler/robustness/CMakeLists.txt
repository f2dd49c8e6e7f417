# The compiler against random, mutated and pathological input (ARCHITECTURE.md: it never crashes,
# hangs or throws on user input), including the regression inputs in crashers/. Bounded: a few
# seconds of random work in a Debug build.
huddle_add_test(robustness_test SOURCES robustness_test.cpp LIBS huddle_compiler)
# One test runs the real `huddle check`; build it first when it exists.
if(TARGET huddle)
  add_dependencies(robustness_test huddle)
endif()
