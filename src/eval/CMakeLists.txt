socnav_module(eval
  SOURCES line_plot.cpp trajectory_figure.cpp trajectory_io.cpp
  DEPENDS socnav::sim
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json PkgConfig::CAIRO)
