# Writes the prelude's text into a C++ source as a raw string literal, so the compiler carries
# it without reading any file at run time. Called as: cmake -DINPUT=… -DOUTPUT=… -P embed.cmake
file(READ ${INPUT} text)
string(FIND "${text}" ")prelude\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "prelude.play contains the raw-string delimiter )prelude\"")
endif()
file(WRITE ${OUTPUT}.tmp
  "// Generated from compiler/prelude/prelude.play by embed.cmake. Do not edit.\n"
  "#include \"compiler/prelude.h\"\n\n"
  "namespace huddle::compiler {\n"
  "std::string_view prelude_text() {\n"
  "  return R\"prelude(${text})prelude\";\n"
  "}\n"
  "}  // namespace huddle::compiler\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
