find_package(PNG REQUIRED)
socnav_module(sensors
  SOURCES camera.cpp config_io.cpp image_io.cpp scene.cpp
  DEPENDS socnav::sim
  PRIVATE_DEPENDS PNG::PNG)
