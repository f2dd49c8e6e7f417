# The language server's pure logic (lsp/): positions in UTF-16, completion in context, and the
# workspace's answers, without a client. editors/tests/lsp.test.mjs drives the real `huddle lsp`.
huddle_add_test(lsp_test SOURCES position_test.cpp completion_test.cpp workspace_test.cpp
                LIBS huddle_lsp)
