socnav_module(expert
  SOURCES social_force_expert.cpp
  DEPENDS socnav::sim)
