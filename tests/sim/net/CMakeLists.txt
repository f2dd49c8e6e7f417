huddle_add_test(network_test SOURCES network_test.cpp LIBS huddle_net)
