# The viewer's tests (web/tests/), under node's own test runner. When Node, Chromium or the npm
# packages are missing the tests are still registered, and fail saying how to install them: a
# suite that skips the viewer silently would pass on a machine where the viewer was never tested.
find_program(HUDDLE_NODE node)
set(web_tests ${PROJECT_SOURCE_DIR}/web/tests)

# Unit tests of the modules that need no page (web/tests/unit/): one CTest test per file, named
# after the module it tests. Node alone runs them: no server, no browser, no npm package; the
# metrics test plays a short match with the huddle executable (HUDDLE_BIN).
file(GLOB web_unit_tests CONFIGURE_DEPENDS ${web_tests}/unit/*.test.mjs)
if(HUDDLE_NODE)
  foreach(file ${web_unit_tests})
    get_filename_component(module ${file} NAME_WE)
    add_test(NAME WebUnitTest.${module} COMMAND ${HUDDLE_NODE} --test ${file}
             WORKING_DIRECTORY ${web_tests})
    set_tests_properties(WebUnitTest.${module} PROPERTIES TIMEOUT 60 LABELS "web;fast")
    if(TARGET huddle)
      set_tests_properties(WebUnitTest.${module} PROPERTIES
                           ENVIRONMENT HUDDLE_BIN=$<TARGET_FILE:huddle>)
    endif()
  endforeach()
else()
  add_test(NAME WebUnitTest
           COMMAND ${CMAKE_COMMAND}
                   "-DWHY=the viewer's unit tests need node: run scripts/install-deps.sh --browser"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fail.cmake)
  set_tests_properties(WebUnitTest PROPERTIES LABELS "web;fast")
endif()

# The browser tests: a real `huddle serve` and the page in Debian's Chromium, driven by
# playwright-core. One CTest test for the whole session, since its steps share one server and
# one page.
if(NOT TARGET huddle)
  return()
endif()

set(HUDDLE_CHROMIUM /usr/bin/chromium)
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
# A match at 2x speed, a restart, a replay and a small experiment's results take under a minute;
# the margin is for a loaded machine running the rest of the suite beside it.
set_tests_properties(WebViewerBrowserTest PROPERTIES TIMEOUT 400 LABELS browser)

# The viewer of an adapting team (adaptation.test.mjs): its own server and artefacts folder, so
# that it may run beside the session above.
set(adaptation_artifacts ${PROJECT_BINARY_DIR}/web-adaptation-artifacts)
if(HUDDLE_NODE AND EXISTS ${HUDDLE_CHROMIUM})
  add_test(NAME WebAdaptationBrowserTest
           COMMAND ${CMAKE_COMMAND} -E env HUDDLE_BIN=$<TARGET_FILE:huddle>
                   HUDDLE_ARTIFACTS=${adaptation_artifacts} TMPDIR=${adaptation_artifacts}/tmp
                   ${HUDDLE_NODE} --test adaptation.test.mjs
           WORKING_DIRECTORY ${web_tests})
else()
  add_test(NAME WebAdaptationBrowserTest
           COMMAND ${CMAKE_COMMAND}
                   "-DWHY=the browser tests need node and ${HUDDLE_CHROMIUM}: run scripts/install-deps.sh --browser"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fail.cmake)
endif()
set_tests_properties(WebAdaptationBrowserTest PROPERTIES TIMEOUT 300 LABELS browser)
