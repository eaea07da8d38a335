// What a crowd looks like, recorded and simulated: speeds, nearest neighbours, near contacts.

#include "socnav/crowds/free_run.h"

#include <gtest/gtest.h>

#include <sstream>

#include "socnav/sim/recording.h"

namespace socnav::crowds {
namespace {

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

sim::AgentState at(const Vec2& position, const Vec2& velocity = Vec2::Zero()) {
  sim::AgentState a;
  a.position = position;
  a.velocity = velocity;
  return a;
}

TEST(CrowdShape, SpeedsNearestNeighboursAndNearContactsOfHandPlacedPeople) {
  // the robot (left out), three people in a row 0.5 m and 1.5 m apart, one offstage
  const sim::AgentState robot = at(Vec2(0, -100));
  const std::vector<std::vector<sim::AgentState>> frames = {
      {robot, at({0, 0}, {1, 0}), at({0.5, 0}, {0, 2}), at({2, 0}), at(sim::offstage_position(4), {3, 0})}};
  const CrowdShape c = shape_of(frames, 0.25);
  EXPECT_EQ(c.person_frames, 3u);
  // speeds 0, 1, 2 m/s; nearest 0.5, 0.5, 1.5 m
  EXPECT_DOUBLE_EQ(c.speed_mps.median, 1.0);
  EXPECT_NEAR(c.speed_mps.p90, 1.8, 1e-12);
  EXPECT_DOUBLE_EQ(c.nearest_m.median, 0.5);
  EXPECT_NEAR(c.nearest_m.p90, 1.3, 1e-12);
  // gaps 0, 0 and 1 m: two of three under 0.1 m
  EXPECT_DOUBLE_EQ(c.near_contact_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(shape_of(frames, 0.2).near_contact_rate, 2.0 / 3.0) << "gap 0.1 m is not under 0.1 m";
  EXPECT_DOUBLE_EQ(shape_of(frames, 0.19).near_contact_rate, 0.0);
}

// two people walking 1 m/s side by side, 3 m apart, for 4 s
sim::Recording side_by_side() {
  std::stringstream rows;
  for (int k = 0; k <= 10; ++k) {
    for (int id = 1; id <= 2; ++id) rows << 10 * k << " " << id << " " << 0.4 * k << " " << 3.0 * id << "\n";
  }
  return sim::parse_recording(rows, "side_by_side.txt");
}

TEST(FreeRun, RecordedAndSimulatedWalkersFarApartWalkAlike) {
  const FreeRun run = free_run(side_by_side(), sim::load_sim_config(kPaths.sim("paper")), 0.25);
  // sampled at 0, 0.4, ..., 4.0 s, the recording's last annotation: 11 frames of two people
  EXPECT_EQ(run.recorded.person_frames, 22u);
  EXPECT_NEAR(run.recorded.speed_mps.median, 1.0, 1e-9);
  EXPECT_NEAR(run.recorded.nearest_m.median, 3.0, 1e-9);
  EXPECT_EQ(run.recorded.near_contact_rate, 0.0);
  // out of each other's range (3 m) the social force is nothing: each walks its path at its speed
  EXPECT_NEAR(run.simulated.speed_mps.median, 1.0, 1e-9);
  EXPECT_NEAR(run.simulated.nearest_m.median, 3.0, 1e-6);
}

}  // namespace
}  // namespace socnav::crowds
