socnav_module(sensors
  SOURCES camera.cpp config_io.cpp image_io.cpp scene.cpp
  DEPENDS socnav::sim
  PRIVATE_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(socnav_sensors SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
