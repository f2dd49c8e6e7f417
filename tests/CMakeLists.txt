# Tests mirror the sources: tests/compiler/sema/ tests compiler/sema/, and so on. Every folder
# below with a CMakeLists.txt is added; each uses huddle_add_test.
find_package(GTest REQUIRED)
include(GoogleTest)

# Every test carries one of three labels, so that a developer can pick the loop they need:
#   fast     unit tests and short matches: `ctest --preset dev -L fast`, well under a minute
#   slow     a real server over sockets, the compiler's robustness tests, installing the package
#   browser  the viewer in a real Chromium (tests/web/)
# and some a label of what they need beside it (web, editor, install, tsan).
#
# huddle_add_test(NAME [SLOW] SOURCES file… LIBS target… [TSAN test…]): one GoogleTest
# executable, its tests registered with CTest one by one, run from the repository root so tests
# can read plays/. SLOW labels the executable's tests `slow` instead of `fast`. TSAN names
# (Suite.Test, or GoogleTest patterns) the tests that run our own threads against each other, the
# match's agents' thread and the server's I/O lanes; they get the label `tsan` too, and
# scripts/test.sh runs them in the tsan preset (`ctest --preset tsan -L tsan`).
# `cmake --build --preset tsan --target huddle_tsan_tests` builds only the executables they need.
add_custom_target(huddle_tsan_tests)
function(huddle_add_test name)
  cmake_parse_arguments(ARG "SLOW" "" "SOURCES;LIBS;TSAN" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} huddle_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HUDDLE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(speed fast)
  if(ARG_SLOW)
    set(speed slow)
  endif()
  if(ARG_TSAN)
    # Discovered twice, so that each test is registered once: the named ones, then the others.
    list(JOIN ARG_TSAN ":" filter)
    add_dependencies(huddle_tsan_tests ${name})
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "${filter}" TEST_LIST ${name}_tsan_tests)
    # Two labels: gtest_discover_tests splits a list given in PROPERTIES, so they are set by a
    # script CTest reads after the discovered tests, from the list the discovery names.
    set(labels ${CMAKE_CURRENT_BINARY_DIR}/${name}_tsan_labels.cmake)
    file(WRITE ${labels} "foreach(test IN LISTS ${name}_tsan_tests)\n"
                         "  set_tests_properties(\${test} PROPERTIES LABELS \"tsan;${speed}\")\n"
                         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels})
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "*-${filter}" PROPERTIES LABELS ${speed})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${speed})
  endif()
endfunction()

file(GLOB_RECURSE test_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
list(SORT test_lists)
foreach(list_file ${test_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
