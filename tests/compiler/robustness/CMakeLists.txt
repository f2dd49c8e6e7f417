# The compiler against random, mutated and pathological input (ARCHITECTURE.md: it never crashes,
# hangs or throws on user input), including the regression inputs in crashers/. A fixed number
# of random inputs, a few seconds in a Debug build: labelled slow, with the megabyte inputs.
huddle_add_test(robustness_test SLOW SOURCES robustness_test.cpp LIBS huddle_compiler)
# One test runs the real `huddle check`; build it first when it exists.
if(TARGET huddle)
  add_dependencies(robustness_test huddle)
endif()
