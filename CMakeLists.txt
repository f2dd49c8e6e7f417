cmake_minimum_required(VERSION 3.25)
project(huddle VERSION 0.1.0 LANGUAGES CXX)

# The pipeline, one library per folder, dependencies one way only:
#   grammar/ -> compiler/ -> (IR) -> sim/ -> server/ -> web/ (static files)
# See ARCHITECTURE.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HUDDLE_WERROR "Treat warnings as errors" OFF)
option(HUDDLE_BUILD_TESTS "Build the test suite" ON)
option(HUDDLE_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(HUDDLE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

find_package(antlr4-runtime 4.9 CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(box2d 2.4 CONFIG REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # the server's TLS (--tls-cert), through Asio's ssl
find_package(Threads REQUIRED)
find_program(ANTLR4_TOOL antlr4 REQUIRED)

# Every target of ours gets these; foreign code (generated parser, runtime headers) does not.
add_library(huddle_warnings INTERFACE)
target_compile_options(huddle_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${HUDDLE_WERROR}>:-Werror>)

# Deterministic floating point: without this GCC fuses our arithmetic into FMA instructions and
# the same seed stops giving the same match on another build (see docs/determinism in
# ARCHITECTURE.md).
add_compile_options(-ffp-contract=off)

# Includes are written from the repository root: #include "compiler/sema/resolve.h".
include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(ir)
add_subdirectory(compiler)
add_subdirectory(lsp)
add_subdirectory(sim)
add_subdirectory(experiment)
add_subdirectory(server)
add_subdirectory(cli)

# --- Installing: `cmake --install BUILD --prefix P`, and the Debian package (`cpack` in BUILD).
# huddle finds its share folder from its own path (cli/install_paths.h), so P may be anywhere.
include(GNUInstallDirs)
set(HUDDLE_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/huddle)
install(TARGETS huddle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY web/ DESTINATION ${HUDDLE_SHARE_DIR}/web
        PATTERN tests EXCLUDE PATTERN node_modules EXCLUDE)
install(DIRECTORY plays experiments docs editors DESTINATION ${HUDDLE_SHARE_DIR}
        PATTERN node_modules EXCLUDE REGEX "editors/tests" EXCLUDE)
install(FILES README.md ARCHITECTURE.md DESTINATION ${HUDDLE_SHARE_DIR})
# The man pages, written by the huddle just built from its own --help texts.
set(HUDDLE_MAN_DIR ${PROJECT_BINARY_DIR}/man)
add_custom_command(OUTPUT ${HUDDLE_MAN_DIR}/huddle.1
                   COMMAND $<TARGET_FILE:huddle> --man-pages ${HUDDLE_MAN_DIR}
                   DEPENDS huddle
                   COMMENT "Writing the man pages from huddle's --help texts")
add_custom_target(huddle_man_pages ALL DEPENDS ${HUDDLE_MAN_DIR}/huddle.1)
install(DIRECTORY ${HUDDLE_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME huddle)
set(CPACK_PACKAGE_VENDOR "Huddle")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Coordination server for robot teams: playbook compiler, simulated matches, live viewer")
set(CPACK_PACKAGE_CONTACT "Huddle developers <huddle@localhost>")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # huddle_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the shared libraries' packages, from dpkg-shlibdeps
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)

if(HUDDLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HUDDLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HUDDLE_FUZZ)
  add_subdirectory(fuzz)
endif()
