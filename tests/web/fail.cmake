# Fails a CTest test with the message in WHY (tests/web/CMakeLists.txt: a missing tool).
message(FATAL_ERROR "${WHY}")
