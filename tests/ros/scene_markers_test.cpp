// socnav_sim's RViz markers for a scenario with obstacles, against the world's own state.

#include <gtest/gtest.h>

#include <cmath>

#include "scene_markers.h"
#include "socnav/sim/config.h"

namespace socnav {
namespace {

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

std::vector<visualization_msgs::Marker> in_namespace(const visualization_msgs::MarkerArray& a, const std::string& ns) {
  std::vector<visualization_msgs::Marker> out;
  for (const auto& m : a.markers) {
    if (m.ns == ns) out.push_back(m);
  }
  return out;
}

TEST(SceneMarkers, ObstaclesStandWhereTheSeedPlacedThem) {
  sim::World world(sim::load_world_spec(kPaths, "hall_boxes"));
  world.reset(9001);
  const auto markers = ros_nodes::scene_markers(ros::Time(1.5), world, "odom");
  const auto obstacles = in_namespace(markers, "obstacles");
  ASSERT_EQ(obstacles.size(), world.state().obstacles.size());
  ASSERT_EQ(obstacles.size(), 3u);
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const sim::Obstacle& o = world.state().obstacles[k];
    const visualization_msgs::Marker& m = obstacles[k];
    EXPECT_EQ(m.id, int(k));
    EXPECT_EQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.type, visualization_msgs::Marker::CUBE);
    EXPECT_DOUBLE_EQ(m.pose.position.x, o.centre.x());
    EXPECT_DOUBLE_EQ(m.pose.position.y, o.centre.y());
    EXPECT_DOUBLE_EQ(m.pose.position.z, o.height_m / 2);
    EXPECT_DOUBLE_EQ(m.scale.x, 2 * o.half_size_m.x());
    EXPECT_DOUBLE_EQ(m.scale.y, 2 * o.half_size_m.y());
    EXPECT_DOUBLE_EQ(m.scale.z, o.height_m);
    // the box's yaw about z, as a unit quaternion
    EXPECT_NEAR(2 * std::atan2(m.pose.orientation.z, m.pose.orientation.w), o.yaw_rad, 1e-12);
    EXPECT_NEAR(m.color.r * 255, 150, 1e-3);
    EXPECT_NEAR(m.color.g * 255, 110, 1e-3);
  }
  // everything else is still there: three group members, the walls, the goal
  EXPECT_EQ(in_namespace(markers, "pedestrians").size(), 3u);
  EXPECT_EQ(in_namespace(markers, "walls").at(0).points.size(), 8u);
  EXPECT_EQ(in_namespace(markers, "goal").size(), 1u);
}

TEST(SceneMarkers, APillarIsACylinderOfItsRadiusAndHeight) {
  sim::World world(sim::load_world_spec(kPaths, "pillar_corridor"));
  world.reset(7003);
  const auto obstacles = in_namespace(ros_nodes::scene_markers(ros::Time(0), world, "map"), "obstacles");
  ASSERT_EQ(obstacles.size(), 1u);
  const sim::Obstacle& pillar = world.state().obstacles[0];
  EXPECT_EQ(obstacles[0].type, visualization_msgs::Marker::CYLINDER);
  EXPECT_DOUBLE_EQ(obstacles[0].scale.x, 2 * pillar.radius_m);
  EXPECT_DOUBLE_EQ(obstacles[0].scale.z, 2.5);
  EXPECT_DOUBLE_EQ(obstacles[0].pose.position.x, pillar.centre.x());
  // no obstacles: no obstacle markers
  sim::World passing(sim::load_world_spec(kPaths, "passing"));
  EXPECT_TRUE(in_namespace(ros_nodes::scene_markers(ros::Time(0), passing, "map"), "obstacles").empty());
}

}  // namespace
}  // namespace socnav
