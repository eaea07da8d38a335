# The ROS 1 nodes (Debian's roscpp, found by pkg-config): socnav_navigator runs a policy
# file on a robot, socnav_sim runs a scenario as one. They go into build/ros/socnav with
# package.xml and the launch files, so that `ROS_PACKAGE_PATH=build/ros roslaunch socnav ...`
# finds them. (Targets ros_*: socnav_sim is the simulator library's.)
set(SOCNAV_ROS_PACKAGE_DIR ${PROJECT_BINARY_DIR}/ros/socnav)

add_executable(ros_navigator navigator_node.cpp)
target_link_libraries(ros_navigator PRIVATE socnav::deploy PkgConfig::ROSCPP socnav_warnings)

# the scene as RViz markers, apart so that tests/ros can check them without a ROS master
add_library(ros_scene_markers STATIC scene_markers.cpp)
target_link_libraries(ros_scene_markers PUBLIC socnav::sim PkgConfig::ROSCPP PRIVATE socnav_warnings)
target_include_directories(ros_scene_markers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(ros_sim sim_node.cpp)
target_link_libraries(ros_sim PRIVATE ros_scene_markers socnav::deploy socnav::sensors socnav::sim PkgConfig::ROSCPP
                                      socnav_warnings)
target_compile_definitions(ros_sim PRIVATE SOCNAV_DEFAULT_CONFIGS="${PROJECT_SOURCE_DIR}/configs")

set_target_properties(ros_navigator PROPERTIES OUTPUT_NAME socnav_navigator RUNTIME_OUTPUT_DIRECTORY ${SOCNAV_ROS_PACKAGE_DIR})
set_target_properties(ros_sim PROPERTIES OUTPUT_NAME socnav_sim RUNTIME_OUTPUT_DIRECTORY ${SOCNAV_ROS_PACKAGE_DIR})
configure_file(package.xml ${SOCNAV_ROS_PACKAGE_DIR}/package.xml COPYONLY)
configure_file(launch/socnav_sim.launch ${SOCNAV_ROS_PACKAGE_DIR}/launch/socnav_sim.launch COPYONLY)
configure_file(launch/socnav_turtlebot3.launch ${SOCNAV_ROS_PACKAGE_DIR}/launch/socnav_turtlebot3.launch COPYONLY)
