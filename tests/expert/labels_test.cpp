// Frame labels for hand-built states, against values computed here by hand or taken from
// the independent social force reference file.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "socnav/expert/social_force_expert.h"

namespace socnav::expert {
namespace {

Interval fixed(double v) { return {v, v}; }

// the robot plus `n` pedestrians on an open floor; positions set by hand afterwards
sim::World world_with(int n) {
  sim::WorldSpec spec;
  spec.scenario.timeout_s = 60;
  spec.scenario.test_seeds = {1};
  spec.scenario.robot.start = {fixed(0), fixed(0), fixed(0)};
  spec.scenario.robot.goal = {fixed(10), fixed(0)};
  for (int i = 0; i < n; ++i) {
    sim::PedestrianSpawn p;
    p.start = {fixed(50 + i), fixed(50), fixed(0)};
    p.goal = {fixed(60), fixed(50)};
    spec.scenario.pedestrians.push_back(p);
  }
  return sim::World(spec);
}

sim::AgentState agent(const sim::World& w, std::size_t i, const Vec2& p, const Vec2& v, double heading,
                      const Vec2& goal) {
  sim::AgentState a = w.state().agents[i];
  a.position = p;
  a.velocity = v;
  a.heading = heading;
  a.goal = goal;
  return a;
}

const Perception kCamera{70.0, 3.5};

// reference case "head_on_slightly_left": agent (0,0) v (1.2,0) facing +x, neighbour (2,0.1) v (-1.2,0)
const Vec2 kReference(-0.3467998826715101, -0.36547573743839007);

TEST(Labels, SocialForceMatchesReferenceAndTurnsWithTheAgent) {
  for (const double turn : {0.0, kPi / 2, 2.5}) {
    sim::World w = world_with(1);
    // the whole reference scene turned by `turn` about the origin: the label, in the
    // agent's own frame, must not change
    w.set_agents({agent(w, 0, Vec2::Zero(), rotate(Vec2(1.2, 0), turn), turn, rotate(Vec2(10, 0), turn)),
                  agent(w, 1, rotate(Vec2(2.0, 0.1), turn), rotate(Vec2(-1.2, 0), turn), turn + kPi,
                        rotate(Vec2(-10, 0.1), turn))});
    const FrameLabels l = SocialForceExpert().label(w, 0, kCamera);
    EXPECT_NEAR(l.social_force.x(), kReference.x(), 1e-9) << turn;
    EXPECT_NEAR(l.social_force.y(), kReference.y(), 1e-9) << turn;
    EXPECT_NEAR(l.velocity.x(), 1.2, 1e-12);
    EXPECT_NEAR(l.velocity.y(), 0.0, 1e-12);
    EXPECT_NEAR(l.desired_force.x(), 1.0, 1e-12);
    EXPECT_NEAR(l.desired_force.y(), 0.0, 1e-12);
  }
}

TEST(Labels, OnlyWhatTheCameraSeesCounts) {
  sim::World w = world_with(1);
  auto social_with_neighbour_at = [&](const Vec2& p) {
    w.set_agents(
        {agent(w, 0, Vec2::Zero(), Vec2(1, 0), 0.0, Vec2(10, 0)), agent(w, 1, p, Vec2(-1, 0), kPi, Vec2(-10, p.y()))});
    return SocialForceExpert().label(w, 0, kCamera).social_force;
  };
  // 40 degrees to the side: outside the 70 degree camera
  EXPECT_EQ(social_with_neighbour_at(2.0 * unit_from_angle(deg_to_rad(40))), Vec2::Zero());
  // 3.2 m ahead: beyond the model's 3 m neighbour range but inside the camera's 3.5 m
  EXPECT_GT(social_with_neighbour_at(Vec2(3.2, 0.2)).norm(), 1e-3);
  EXPECT_EQ(social_with_neighbour_at(Vec2(3.6, 0.2)), Vec2::Zero());
}

TEST(Labels, DesiredForceIsTheGoalDirectionInTheAgentFrame) {
  sim::World w = world_with(0);
  // facing +y; a goal at -x lies to the agent's left
  w.set_agents({agent(w, 0, Vec2(1, 1), Vec2::Zero(), kPi / 2, Vec2(-3, 1))});
  const FrameLabels l = SocialForceExpert().label(w, 0, kCamera);
  EXPECT_NEAR(l.desired_force.x(), 0.0, 1e-12);
  EXPECT_NEAR(l.desired_force.y(), 1.0, 1e-12);
}

// A lone pedestrian with v = (1, 0), v0 = 1.2 and its goal straight to its left:
// next v = 0.8 * (1, 0) + 0.1 * 2 * 1.2 * (0, 1) = (0.8, 0.24); divided by v0.
TEST(Labels, PedestrianActionIsNextVelocityOverItsTopSpeed) {
  sim::World w = world_with(1);
  sim::AgentState ped = agent(w, 1, Vec2(0, 0), Vec2(1, 0), 0.0, Vec2(0, 10));
  ped.preferred_speed_mps = 1.2;
  w.set_agents({agent(w, 0, Vec2(0, -30), Vec2::Zero(), 0.0, Vec2(10, -30)), ped});
  const FrameLabels l = SocialForceExpert().label(w, 1, kCamera);
  EXPECT_NEAR(l.action.x(), 0.8 / 1.2, 1e-12);
  EXPECT_NEAR(l.action.y(), 0.24 / 1.2, 1e-12);
}

TEST(Labels, RobotActionIsTheExpertCommandOverPlatformSpeed) {
  sim::World w = world_with(1);
  w.set_agents({agent(w, 0, Vec2::Zero(), Vec2(0.6, 0), 0.3, Vec2(10, 3)),
                agent(w, 1, Vec2(2, 0.8), Vec2(-1, 0), kPi, Vec2(-10, 0))});
  const SocialForceExpert expert;
  const sim::VelocityCommand c = expert.command(w);
  const FrameLabels l = expert.label(w, 0, kCamera);
  EXPECT_NEAR(l.action.x(), c.forward_mps / 1.2, 1e-12);
  EXPECT_NEAR(l.action.y(), c.left_mps / 1.2, 1e-12);
  EXPECT_LE(l.action.norm(), 1.0 + 1e-12);
}

}  // namespace
}  // namespace socnav::expert
