# The editor support's tests (editors/tests/): the VS Code extension's TextMate grammar under
# vscode-textmate, under node's own test runner. Registered even when Node or the npm packages
# are missing, failing with how to install them (as the viewer's test does).
find_program(HUDDLE_NODE node)
set(editor_tests ${PROJECT_SOURCE_DIR}/editors/tests)

if(HUDDLE_NODE AND EXISTS ${editor_tests}/node_modules/vscode-textmate)
  add_test(NAME EditorGrammarTest COMMAND ${HUDDLE_NODE} --test grammar.test.mjs
           WORKING_DIRECTORY ${editor_tests})
else()
  add_test(NAME EditorGrammarTest
           COMMAND ${CMAKE_COMMAND}
                   "-DWHY=the editor tests need node and their npm packages: run scripts/install-deps.sh --browser"
                   -P ${PROJECT_SOURCE_DIR}/tests/web/fail.cmake)
endif()
set_tests_properties(EditorGrammarTest PROPERTIES TIMEOUT 120 LABELS editor)
