// The trajectory file's schema (as docs/formats.md documents it) and the trajectory figure.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "socnav/core/io.h"
#include "socnav/eval/trajectory_figure.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/expert/social_force_expert.h"

namespace socnav {
namespace {

sim::Trajectory expert_episode(const std::string& scenario, std::uint64_t seed) {
  sim::World world(sim::load_world_spec({SOCNAV_CONFIGS_DIR}, scenario));
  const expert::SocialForceExpert expert;
  sim::Trajectory t;
  sim::run_episode(
      world, seed, [&](const sim::World& w) { return expert.command(w); }, &t);
  return t;
}

TEST(TrajectoryFile, HasTheDocumentedSchema) {
  const sim::Trajectory t = expert_episode("group_passing_out", 4001);
  const auto j = nlohmann::json::parse(eval::trajectory_to_json(t));
  EXPECT_EQ(j["scenario"], "group_passing_out");
  EXPECT_EQ(j["seed"], 4001);
  EXPECT_DOUBLE_EQ(j["dt_s"].get<double>(), 0.1);
  ASSERT_EQ(j["agents"].size(), 3u);
  EXPECT_EQ(j["agents"][0]["kind"], "robot");
  EXPECT_TRUE(j["agents"][0]["group"].is_null());
  EXPECT_EQ(j["agents"][1]["kind"], "pedestrian");
  EXPECT_EQ(j["agents"][1]["group"], 0);
  for (const char* key : {"id", "radius_m", "preferred_speed_mps"}) EXPECT_TRUE(j["agents"][1].contains(key)) << key;
  ASSERT_EQ(j["steps"].size(), t.frames.size());
  const auto& last = j["steps"].back();
  EXPECT_NEAR(last["t_s"].get<double>(), j["outcome"]["travel_time_s"].get<double>(), 1e-12);
  for (const char* key : {"id", "x", "y", "vx", "vy", "heading", "goal_x", "goal_y"}) {
    EXPECT_TRUE(last["states"][1].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(last["states"][0]["x"].get<double>(), t.frames.back()[0].position.x());
  EXPECT_EQ(j["outcome"]["reached_goal"], true);
  EXPECT_EQ(j["outcome"]["collisions"], 0);
  EXPECT_GT(j["outcome"]["min_dist_m"].get<double>(), 0.5);
}

TEST(TrajectoryFigure, WritesAPngOfTheGridSize) {
  const sim::Trajectory a = expert_episode("passing", 1001), b = expert_episode("crossing", 3001);
  const std::string path = (std::filesystem::temp_directory_path() / "socnav_fig_test.png").string();
  eval::write_trajectory_figure(path, {{"a", {&a}}, {"b", {&b}}}, 2);
  const std::string png = read_file(path);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // IHDR width and height, big-endian at bytes 16 and 20: two 520 x 400 panels side by side
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 1040u);
  EXPECT_EQ(be32(20), 400u);
}

}  // namespace
}  // namespace socnav
