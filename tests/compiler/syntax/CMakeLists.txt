huddle_add_test(parse_test SOURCES parse_test.cpp LIBS huddle_syntax huddle_diag)
# The scanner is checked against the generated lexer, so this test links the generated code.
huddle_add_test(scanner_test SOURCES scanner_test.cpp LIBS huddle_syntax huddle_syntax_gen)
# fmt over every playbook compares the IR before and after, so it links the whole compiler.
huddle_add_test(format_test SOURCES format_test.cpp LIBS huddle_compiler huddle_ir)
