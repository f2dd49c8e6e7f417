# huddle_sim_common: header-only types and random streams every simulator layer shares.
add_library(huddle_sim_common INTERFACE)
target_link_libraries(huddle_sim_common INTERFACE Eigen3::Eigen)
