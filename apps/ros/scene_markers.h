#pragma once
// What socnav_sim shows in RViz: the scene as visualization_msgs markers.

#include <geometry_msgs/Quaternion.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "socnav/sim/world.h"

namespace socnav::ros_nodes {

/// A rotation by `yaw` radians about z.
geometry_msgs::Quaternion yaw_quaternion(double yaw);

/// Pedestrians (cylinders, namespace "pedestrians", id = agent id), walls (one line list,
/// "walls"), static obstacles as they stand this episode ("obstacles", id = index: a
/// cylinder, or a cube turned by the box's yaw, of the obstacle's height, in the camera's
/// obstacle colour) and the goal (a sphere, "goal"), in `frame`.
visualization_msgs::MarkerArray scene_markers(const ros::Time& t, const sim::World& world, const std::string& frame);

}  // namespace socnav::ros_nodes
