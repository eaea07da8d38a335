# Deployment: real depth frames preprocessed like the simulator's, the policy file, and
# the navigator that turns frames and a goal into platform commands (OpenCV, LibTorch).
socnav_module(deploy
  SOURCES depth_preprocessor.cpp navigator.cpp policy_file.cpp
  DEPENDS socnav::core socnav::sim socnav::sensors
  PRIVATE_DEPENDS socnav::learn socnav::rollout opencv_core opencv_imgproc)
target_include_directories(socnav_deploy SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
