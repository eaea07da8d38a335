socnav_module(crowds
  SOURCES prediction.cpp social_force_predictor.cpp statistics.cpp
  DEPENDS socnav::core socnav::sim
  PRIVATE_DEPENDS Threads::Threads)
