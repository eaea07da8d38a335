socnav_module(crowds
  SOURCES prediction.cpp sim_preset.cpp social_force_predictor.cpp statistics.cpp
  DEPENDS socnav::core socnav::sim
  PRIVATE_DEPENDS Threads::Threads)
