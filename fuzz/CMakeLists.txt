# libFuzzer targets (option HUDDLE_FUZZ, preset `fuzz`: clang++-14). Run with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HUDDLE_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

# Our code gets coverage feedback, AddressSanitizer and UndefinedBehaviorSanitizer, and any UB
# aborts so that the fuzzer records it as a crash. The generated parser gets coverage and ASan
# (its paths are the grammar's, worth steering by) but no UBSan: its code is ANTLR's, not ours.
# The ANTLR runtime itself is the distribution's GCC build and stays uninstrumented.
set(huddle_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
# The server's own code (the protocol parser, the HTTP routes) gets the same; the simulator it
# links is only reached through a Match that is built and never stepped, and stays as it is.
foreach(lib huddle_diag huddle_ir huddle_syntax huddle_compiler huddle_server)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${huddle_sanitizers})
endforeach()
target_compile_options(huddle_syntax_gen PRIVATE -fsanitize=fuzzer-no-link,address
                                                 -fno-omit-frame-pointer)

# huddle_fuzz_target(NAME LIBS…): NAME.cpp linked with libFuzzer's main and the sanitizers.
function(huddle_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} huddle_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${huddle_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${huddle_sanitizers})
endfunction()

# The compiler: any bytes as a playbook.
huddle_fuzz_target(compiler_fuzz huddle_compiler)
# The WebSocket command parser: any bytes as one text frame (seeds: fuzz/seeds/protocol/).
huddle_fuzz_target(protocol_fuzz huddle_server)
# The HTTP request parser and the routes: any bytes as a request (seeds: fuzz/seeds/http/),
# against the source tree's plays/ and web/.
huddle_fuzz_target(http_fuzz huddle_server)
target_compile_definitions(http_fuzz PRIVATE HUDDLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The seed corpus: every realistic playbook, the adaptive test playbook (weighted selection,
# ADAPT and every kind of OUTCOME) and the prelude, copied next to the binary at build time (the
# fuzzer writes what it finds into a working corpus of its own, never into these).
file(GLOB seed_plays CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plays/*.play)
set(seed_files ${seed_plays} ${PROJECT_SOURCE_DIR}/tests/compiler/testdata/valid/adaptive.play
               ${PROJECT_SOURCE_DIR}/compiler/prelude/prelude.play)
set(seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(
  OUTPUT ${seed_dir}/.stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${seed_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${seed_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${seed_files} ${seed_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${seed_dir}/.stamp
  DEPENDS ${seed_files}
  COMMENT "Copying the fuzzing seed corpus"
  VERBATIM)
add_custom_target(compiler_fuzz_seeds DEPENDS ${seed_dir}/.stamp)
add_dependencies(compiler_fuzz compiler_fuzz_seeds)
