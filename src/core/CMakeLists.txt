socnav_module(core
  SOURCES config.cpp io.cpp output.cpp rng.cpp text.cpp
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS yaml-cpp)
