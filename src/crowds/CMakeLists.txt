socnav_module(crowds
  SOURCES calibration.cpp free_run.cpp prediction.cpp sim_preset.cpp social_force_predictor.cpp statistics.cpp
  DEPENDS socnav::core socnav::sim
  PRIVATE_DEPENDS PkgConfig::NLOPT Threads::Threads)
