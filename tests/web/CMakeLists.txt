# The viewer's browser tests (web/tests/): a real `huddle serve` and the page in Debian's
# Chromium, driven by playwright-core under node's own test runner. One CTest test for the whole
# session, since its steps share one server and one page.
#
# When Node, Chromium or the npm packages are missing the test is still registered, and fails
# saying how to install them: a suite that skips the viewer silently would pass on a machine
# where the viewer was never tested.
if(NOT TARGET huddle)
  return()
endif()

find_program(HUDDLE_NODE node)
set(HUDDLE_CHROMIUM /usr/bin/chromium)
set(web_tests ${PROJECT_SOURCE_DIR}/web/tests)
set(artifacts ${PROJECT_BINARY_DIR}/web-test-artifacts)

if(HUDDLE_NODE AND EXISTS ${HUDDLE_CHROMIUM})
  add_test(NAME WebViewerBrowserTest
           COMMAND ${CMAKE_COMMAND} -E env HUDDLE_BIN=$<TARGET_FILE:huddle>
                   HUDDLE_ARTIFACTS=${artifacts} TMPDIR=${artifacts}/tmp
                   ${HUDDLE_NODE} --test viewer.test.mjs
           WORKING_DIRECTORY ${web_tests})
else()
  add_test(NAME WebViewerBrowserTest
           COMMAND ${CMAKE_COMMAND}
                   "-DWHY=the browser tests need node and ${HUDDLE_CHROMIUM}: run scripts/install-deps.sh --browser"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fail.cmake)
endif()
# A match at 4x speed, a restart and a replay take about a minute; the margin is for a loaded
# machine running the rest of the suite beside it.
set_tests_properties(WebViewerBrowserTest PROPERTIES TIMEOUT 400 LABELS browser)
