# huddle_experiment: `huddle experiment`'s library. An experiment file (experiment_file.h) says
# which matches or trials to play and what to measure; the runner plays them on every core
# (runner.h), each trial's result appended to the output folder as it finishes; the summary
# (summary.h) and its statistics (stats.h, through Boost.Math) turn the trials into the tables,
# CSV, JSON, SVG plots and HTML report people read; slurm.h spreads one experiment over a Slurm
# job array. It sits after the match records in the pipeline: it plays matches through
# sim/match and reads their typed records, and knows nothing of the server. nlohmann-json stays
# in the *_json.cpp files.
file(GLOB experiment_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(experiment_sources)
  add_library(huddle_experiment STATIC ${experiment_sources})
  target_link_libraries(huddle_experiment
    PUBLIC huddle_match huddle_compiler Boost::headers Threads::Threads
    PRIVATE nlohmann_json::nlohmann_json huddle_warnings)
endif()
