# The compiler, one library per phase:
#   huddle_diag    diag/    sources, diagnostics and their console/JSON emitters
#   huddle_syntax  syntax/  ANTLR parse tree -> AST (the only place that includes ANTLR)
#   huddle_compiler sema/ lower/ and the driver: names, types, checks, lowering, the prelude

# huddle_library(NAME DIR… LIBS…): a static library of every .cpp in the folders.
function(huddle_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;LIBS;EXTRA_SOURCES" ${ARGN})
  set(sources ${ARG_EXTRA_SOURCES})
  foreach(dir ${ARG_DIRS})
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${dir_sources})
  endforeach()
  add_library(${name} STATIC ${sources})
  target_link_libraries(${name} PUBLIC ${ARG_LIBS} PRIVATE huddle_warnings)
endfunction()

huddle_library(huddle_diag DIRS diag LIBS nlohmann_json::nlohmann_json)

# --- syntax: generate the ANTLR parser into the build tree at build time, never committed.
set(grammar ${PROJECT_SOURCE_DIR}/grammar/Playbook.g4)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/syntax/gen)
set(gen_sources
  ${gen_dir}/PlaybookLexer.cpp ${gen_dir}/PlaybookParser.cpp
  ${gen_dir}/PlaybookVisitor.cpp ${gen_dir}/PlaybookBaseVisitor.cpp)
add_custom_command(
  OUTPUT ${gen_sources}
         ${gen_dir}/PlaybookLexer.h ${gen_dir}/PlaybookParser.h
         ${gen_dir}/PlaybookVisitor.h ${gen_dir}/PlaybookBaseVisitor.h
  COMMAND ${ANTLR4_TOOL} -Dlanguage=Cpp -visitor -no-listener -package huddle::syntax::gen
          -Xexact-output-dir -o ${gen_dir} ${grammar}
  DEPENDS ${grammar}
  COMMENT "Generating the playbook parser from grammar/Playbook.g4"
  VERBATIM)

# clang++ 14 rejects the ANTLR 4.9 headers (dfa::Vocabulary's three `const` vector members delete
# the default constructor InterpreterDataReader.h needs). Clang builds (the libFuzzer targets)
# use a copy made in the build tree with those `const`s removed: same layout, so it links against
# the GCC-built runtime. GCC builds use the installed headers untouched.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(antlr_copy ${CMAKE_CURRENT_BINARY_DIR}/antlr4-runtime-clang)
  file(COPY ${ANTLR4_INCLUDE_DIR}/ DESTINATION ${antlr_copy} PATTERN Vocabulary.h EXCLUDE)
  file(READ ${ANTLR4_INCLUDE_DIR}/Vocabulary.h vocabulary)
  string(REPLACE "std::vector<std::string> const _" "std::vector<std::string> _"
         vocabulary_fixed "${vocabulary}")
  if(vocabulary_fixed STREQUAL vocabulary)
    message(FATAL_ERROR "ANTLR's Vocabulary.h changed: the clang header fix no longer applies")
  endif()
  # Written only when different, so a reconfigure does not rebuild everything.
  file(WRITE ${antlr_copy}.tmp "${vocabulary_fixed}")
  file(COPY_FILE ${antlr_copy}.tmp ${antlr_copy}/Vocabulary.h ONLY_IF_DIFFERENT)
  set(ANTLR4_INCLUDE_DIR ${antlr_copy})
endif()

# The generated code is foreign: compiled without our warnings, its headers included as SYSTEM.
add_library(huddle_syntax_gen STATIC ${gen_sources})
target_include_directories(huddle_syntax_gen SYSTEM PUBLIC ${gen_dir} ${ANTLR4_INCLUDE_DIR})
target_link_libraries(huddle_syntax_gen PUBLIC antlr4_static)
# -fno-char8_t: ANTLR 4.7.2 writes its name tables as u8"…" literals, which are char8_t (not
# char) in C++20.
target_compile_options(huddle_syntax_gen PRIVATE -w -fno-char8_t)
set_target_properties(huddle_syntax_gen PROPERTIES POSITION_INDEPENDENT_CODE ON)

huddle_library(huddle_syntax DIRS syntax LIBS huddle_diag)
target_link_libraries(huddle_syntax PRIVATE huddle_syntax_gen)

# --- the prelude, compiled like any playbook, embedded as a string.
set(prelude ${CMAKE_CURRENT_SOURCE_DIR}/prelude/prelude.play)
set(prelude_cpp ${CMAKE_CURRENT_BINARY_DIR}/prelude_text.cpp)
add_custom_command(
  OUTPUT ${prelude_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${prelude} -DOUTPUT=${prelude_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/prelude/embed.cmake
  DEPENDS ${prelude} ${CMAKE_CURRENT_SOURCE_DIR}/prelude/embed.cmake
  COMMENT "Embedding the prelude"
  VERBATIM)

huddle_library(huddle_compiler DIRS . sema lower EXTRA_SOURCES ${prelude_cpp}
  LIBS huddle_syntax huddle_ir huddle_diag)
