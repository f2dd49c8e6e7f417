huddle_add_test(camera_test SOURCES camera_test.cpp LIBS huddle_perception)
