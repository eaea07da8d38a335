<?xml version="1.0"?>
<!-- lets roslaunch find socnav's nodes: the build copies this file, the nodes and the
     launch files into build/ros/socnav; put build/ros on ROS_PACKAGE_PATH -->
<package format="2">
  <name>socnav</name>
  <version>0.1.0</version>
  <description>Socially compliant navigation from raw depth: the policy as a ROS node, and socnav's simulator as one</description>
  <maintainer email="none@localhost">socnav</maintainer>
  <license>unspecified</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>rosgraph_msgs</depend>
</package>
