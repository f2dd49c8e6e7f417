# The language server behind `huddle lsp`: the compiler's analysis answered in the Language
# Server Protocol's terms. server_json.cpp is the only file here that includes nlohmann-json.
file(GLOB lsp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(huddle_lsp STATIC ${lsp_sources})
target_link_libraries(huddle_lsp PUBLIC huddle_compiler PRIVATE nlohmann_json::nlohmann_json
                      huddle_warnings)
