# The semantic phase, lowering and the driver, through compiler/compile.h: what golden files
# cannot show well (the PB502 analysis case by case, replacement, ordering, determinism).
huddle_add_test(compiler_sema_test
  SOURCES
    compile_test.cpp
    conditions_test.cpp
    lower_test.cpp
    references_test.cpp
    scope_test.cpp
  LIBS huddle_compiler huddle_ir)
