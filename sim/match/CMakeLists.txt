# huddle_match: a whole match (physics, referee, radios, cameras, one agent per robot) stepped in
# a fixed order, its JSON Lines log, and the metrics computed from a log. The only sim library
# that sees both the true world and the agents: it hands each agent only its own observation and
# inbox. nlohmann-json stays in the *_json.cpp files.
add_library(huddle_match STATIC agent_pipeline.cpp fault_script.cpp fault_words.cpp match.cpp
                                match_config.cpp match_events.cpp match_log.cpp metrics.cpp
                                metrics_json.cpp record_json.cpp record_names.cpp
                                weights_json.cpp)
target_link_libraries(huddle_match
  PUBLIC huddle_agent huddle_referee huddle_physics huddle_net huddle_perception huddle_ir
  PRIVATE nlohmann_json::nlohmann_json huddle_warnings)
