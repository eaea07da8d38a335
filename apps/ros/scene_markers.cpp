#include "scene_markers.h"

#include <cmath>

namespace socnav::ros_nodes {
namespace {

visualization_msgs::Marker marker(const ros::Time& t, const std::string& frame, const std::string& ns, int id, int type,
                                  float r, float g, float b) {
  visualization_msgs::Marker m;
  m.header.stamp = t;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = r, m.color.g = g, m.color.b = b, m.color.a = 1.0f;
  return m;
}

void add_obstacles(visualization_msgs::MarkerArray& markers, const ros::Time& t, const sim::World& world,
                   const std::string& frame) {
  const std::vector<sim::Obstacle>& obstacles = world.state().obstacles;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const sim::Obstacle& o = obstacles[k];
    const bool box = o.shape == sim::ObstacleShape::Box;
    // (150, 110, 70): the colour cameras render obstacles in
    visualization_msgs::Marker m =
        marker(t, frame, "obstacles", int(k), box ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER,
               150 / 255.0f, 110 / 255.0f, 70 / 255.0f);
    m.pose.position.x = o.centre.x();
    m.pose.position.y = o.centre.y();
    m.pose.position.z = 0.5 * o.height_m;
    m.scale.z = o.height_m;
    if (box) {
      m.pose.orientation = yaw_quaternion(o.yaw_rad);
      m.scale.x = 2 * o.half_size_m.x();
      m.scale.y = 2 * o.half_size_m.y();
    } else {
      m.scale.x = m.scale.y = 2 * o.radius_m;
    }
    markers.markers.push_back(m);
  }
}

}  // namespace

geometry_msgs::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

visualization_msgs::MarkerArray scene_markers(const ros::Time& t, const sim::World& world, const std::string& frame) {
  visualization_msgs::MarkerArray markers;
  const auto& agents = world.state().agents;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    visualization_msgs::Marker m =
        marker(t, frame, "pedestrians", int(i), visualization_msgs::Marker::CYLINDER, 0.2f, 0.4f, 0.9f);
    m.pose.position.x = agents[i].position.x();
    m.pose.position.y = agents[i].position.y();
    m.pose.position.z = 0.85;
    m.scale.x = m.scale.y = 2 * agents[i].radius_m;
    m.scale.z = 1.7;
    markers.markers.push_back(m);
  }
  visualization_msgs::Marker walls =
      marker(t, frame, "walls", 0, visualization_msgs::Marker::LINE_LIST, 0.8f, 0.76f, 0.69f);
  walls.scale.x = 0.05;
  for (const Segment& w : world.spec().scenario.walls) {
    for (const Vec2& p : {w.a, w.b}) {
      geometry_msgs::Point point;
      point.x = p.x(), point.y = p.y();
      walls.points.push_back(point);
    }
  }
  markers.markers.push_back(walls);
  add_obstacles(markers, t, world, frame);
  const sim::AgentState& robot = world.state().robot();
  visualization_msgs::Marker goal = marker(t, frame, "goal", 0, visualization_msgs::Marker::SPHERE, 0.9f, 0.2f, 0.2f);
  goal.pose.position.x = robot.goal.x(), goal.pose.position.y = robot.goal.y();
  goal.scale.x = goal.scale.y = goal.scale.z = 2 * world.spec().sim.episode.goal_radius_m;
  markers.markers.push_back(goal);
  return markers;
}

}  // namespace socnav::ros_nodes
