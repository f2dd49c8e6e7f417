# The editor support's tests (editors/tests/), under node's own test runner: the VS Code
# extension's TextMate grammar under vscode-textmate, and the real `huddle lsp` driven by
# vscode-languageserver-protocol. Registered even when Node or the npm packages are missing,
# failing with how to install them (as the viewer's test does).
find_program(HUDDLE_NODE node)
set(editor_tests ${PROJECT_SOURCE_DIR}/editors/tests)
set(install_hint "the editor tests need node and their npm packages: run scripts/install-deps.sh --browser")

if(HUDDLE_NODE AND EXISTS ${editor_tests}/node_modules/vscode-textmate)
  add_test(NAME EditorGrammarTest COMMAND ${HUDDLE_NODE} --test grammar.test.mjs
           WORKING_DIRECTORY ${editor_tests})
else()
  add_test(NAME EditorGrammarTest
           COMMAND ${CMAKE_COMMAND} "-DWHY=${install_hint}"
                   -P ${PROJECT_SOURCE_DIR}/tests/web/fail.cmake)
endif()
set_tests_properties(EditorGrammarTest PROPERTIES TIMEOUT 120 LABELS "editor;fast")

if(NOT TARGET huddle)
  return()
endif()
if(HUDDLE_NODE AND EXISTS ${editor_tests}/node_modules/vscode-languageserver-protocol)
  add_test(NAME EditorLspTest
           COMMAND ${CMAKE_COMMAND} -E env HUDDLE_BIN=$<TARGET_FILE:huddle>
                   ${HUDDLE_NODE} --test lsp.test.mjs
           WORKING_DIRECTORY ${editor_tests})
else()
  add_test(NAME EditorLspTest
           COMMAND ${CMAKE_COMMAND} "-DWHY=${install_hint}"
                   -P ${PROJECT_SOURCE_DIR}/tests/web/fail.cmake)
endif()
set_tests_properties(EditorLspTest PROPERTIES TIMEOUT 120 LABELS "editor;fast")
