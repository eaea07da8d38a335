find_package(PNG REQUIRED)
socnav_module(sensors
  SOURCES camera.cpp config_io.cpp image_io.cpp observation.cpp scene.cpp
  DEPENDS socnav::sim
  PRIVATE_DEPENDS PNG::PNG)
