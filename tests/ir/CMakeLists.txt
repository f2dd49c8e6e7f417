huddle_add_test(ir_test
  SOURCES
    features_test.cpp
    ir_json_test.cpp
    ir_loader_test.cpp
    eval_test.cpp
    sample_ir.cpp
  LIBS huddle_ir)
