# huddle_net: the simulated team radio (latency, jitter, loss, outages, rate cap). A template
# over the coordination runtime's payload; the non-template decisions live in network.cpp.
add_library(huddle_net STATIC network.cpp)
target_link_libraries(huddle_net PUBLIC huddle_sim_common huddle_ir PRIVATE huddle_warnings)
