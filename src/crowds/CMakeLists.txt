socnav_module(crowds
  SOURCES free_run.cpp prediction.cpp social_force_predictor.cpp statistics.cpp
  DEPENDS socnav::core socnav::sim)
