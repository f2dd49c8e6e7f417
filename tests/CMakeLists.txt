# Tests mirror the sources: tests/compiler/sema/ tests compiler/sema/, and so on. Every folder
# below with a CMakeLists.txt is added; each uses huddle_add_test.
find_package(GTest REQUIRED)
include(GoogleTest)

# huddle_add_test(NAME SOURCES file… LIBS target…): one GoogleTest executable, its tests
# registered with CTest one by one, run from the repository root so tests can read plays/.
function(huddle_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} huddle_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HUDDLE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB_RECURSE test_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
list(SORT test_lists)
foreach(list_file ${test_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
