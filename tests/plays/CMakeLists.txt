huddle_add_test(plays_test SOURCES plays_test.cpp LIBS huddle_compiler huddle_ir)
