huddle_add_test(parse_test SOURCES parse_test.cpp LIBS huddle_syntax huddle_diag)
