# huddle_ir: the IR, the API between the compiler and the simulator (docs/ir.md): its structs,
# names, JSON, the validating loader and the evaluator. The compiler writes it and the simulator
# reads it; it depends on neither (no ANTLR, no Box2D).
add_library(huddle_ir STATIC eval.cpp features.cpp ir_json.cpp ir_loader.cpp names.cpp validate.cpp)
target_link_libraries(huddle_ir PUBLIC nlohmann_json::nlohmann_json PRIVATE huddle_warnings)
