# huddle_perception: what one robot's camera and self-localisation report. Plain data in and
# out (TrueWorldView -> Observation); the match runner fills the view from physics, so nothing
# here knows Box2D.
add_library(huddle_perception STATIC camera.cpp)
target_link_libraries(huddle_perception PUBLIC huddle_sim_common PRIVATE huddle_warnings)
