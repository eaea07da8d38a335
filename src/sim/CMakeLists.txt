socnav_module(sim
  SOURCES body_contact.cpp config_io.cpp episode.cpp obstacle.cpp pedestrian_step.cpp recorded_crowd.cpp recording.cpp social_force.cpp world.cpp
  DEPENDS socnav::core)
