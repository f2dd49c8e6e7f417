huddle_add_test(golden_test SOURCES golden_test.cpp LIBS huddle_compiler huddle_ir)
