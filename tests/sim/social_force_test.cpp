#include "socnav/sim/social_force.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace socnav::sim {
namespace {

Vec2 vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>()}; }

nlohmann::json load_cases() {
  std::ifstream in(std::string(SOCNAV_TEST_DATA) + "/social_force_vectors.json");
  return nlohmann::json::parse(in);
}

SocialForceParams params_from(const nlohmann::json& p, bool dodge_right) {
  SocialForceParams params;
  params.lambda = p["lambda"];
  params.gamma = p["gamma"];
  params.n = p["n"];
  params.n_prime = p["n_prime"];
  params.neighbour_range_m = p["range_m"];
  params.fov_deg = p["fov_deg"];
  params.dodge_right = dodge_right;
  return params;
}

// Independent reference values (computed outside this code base from the plugin's
// equations) for every case in the file, to 1e-9.
TEST(SocialForce, MatchesReferenceVectors) {
  const nlohmann::json data = load_cases();
  const double tol = data["tolerance"];
  ASSERT_EQ(data["cases"].size(), 15u);
  for (const auto& c : data["cases"]) {
    const SocialForceModel model(params_from(data["parameters"], c["dodge_right"]));
    const Body self{vec(c["agent"]["p"]), vec(c["agent"]["v"]), c["agent"]["heading"]};
    std::vector<Body> others;
    for (const auto& n : c["neighbours"]) others.push_back(Body{vec(n["p"]), vec(n["v"]), 0.0});
    const Vec2 f = model.social_force(self, others);
    const Vec2 expected = vec(c["social_force"]);
    EXPECT_NEAR(f.x(), expected.x(), tol) << c["name"];
    EXPECT_NEAR(f.y(), expected.y(), tol) << c["name"];
  }
}

TEST(SocialForce, NothingFeltOutsideRangeOrFieldOfView) {
  const SocialForceModel model{SocialForceParams{}};
  const Body self{Vec2(0, 0), Vec2(1, 0), 0.0};
  // 3.01 m straight ahead: beyond the 3 m range
  EXPECT_EQ(model.pair_force(self, Body{Vec2(3.01, 0), Vec2(-1, 0), kPi}), Vec2::Zero());
  // 2.99 m ahead: felt
  EXPECT_GT(model.pair_force(self, Body{Vec2(2.99, 0), Vec2(-1, 0), kPi}).norm(), 0.0);
  // 36 degrees off the heading (half field of view is 35): not felt, even close by
  const Vec2 outside = 1.0 * unit_from_angle(deg_to_rad(36));
  EXPECT_EQ(model.pair_force(self, Body{outside, Vec2::Zero(), 0.0}), Vec2::Zero());
  const Vec2 inside = 1.0 * unit_from_angle(deg_to_rad(34));
  EXPECT_GT(model.pair_force(self, Body{inside, Vec2::Zero(), 0.0}).norm(), 0.0);
  // directly behind
  EXPECT_EQ(model.pair_force(self, Body{Vec2(-0.5, 0), Vec2::Zero(), 0.0}), Vec2::Zero());
}

TEST(SocialForce, FieldOfViewFollowsHeadingNotVelocity) {
  const SocialForceModel model{SocialForceParams{}};
  // walking along +x but looking along +y: a neighbour ahead in x is unseen
  const Body looking_up{Vec2(0, 0), Vec2(1, 0), kPi / 2};
  EXPECT_EQ(model.pair_force(looking_up, Body{Vec2(1.5, 0), Vec2::Zero(), 0.0}), Vec2::Zero());
  EXPECT_GT(model.pair_force(looking_up, Body{Vec2(0, 1.5), Vec2::Zero(), 0.0}).norm(), 0.0);
}

TEST(SocialForce, DodgeFlagFlipsOnlyTheLateralTerm) {
  SocialForceParams right, left;
  left.dodge_right = false;
  const Body self{Vec2(0, 0), Vec2(1.2, 0), 0.0};
  const Body other{Vec2(2.0, 0.3), Vec2(-1.2, 0), kPi};
  const Vec2 fr = SocialForceModel(right).pair_force(self, other);
  const Vec2 fl = SocialForceModel(left).pair_force(self, other);
  // by hand: t = unit(lambda (v_i - v_j) + e), and the two forces share the component along t
  const Vec2 e = other.position.normalized();
  const Vec2 t = (2.0 * (self.velocity - other.velocity) + e).normalized();
  EXPECT_NEAR(fr.dot(t), fl.dot(t), 1e-12);
  EXPECT_NEAR(fr.dot(perp_left(t)), -fl.dot(perp_left(t)), 1e-12);
  EXPECT_GT(std::abs(fr.dot(perp_left(t))), 0.05);
  // neighbour on the left: dodging right pushes to -y
  EXPECT_LT(fr.y(), 0.0);
}

TEST(SocialForce, DesiredForceIsPreferredSpeedTowardTarget) {
  const Vec2 f = SocialForceModel::desired_force(Vec2(1, 1), Vec2(4, 5), 1.2);
  EXPECT_NEAR(f.x(), 1.2 * 3 / 5, 1e-12);
  EXPECT_NEAR(f.y(), 1.2 * 4 / 5, 1e-12);
  EXPECT_EQ(SocialForceModel::desired_force(Vec2(1, 1), Vec2(1, 1), 1.2), Vec2::Zero());
}

TEST(ObstacleForce, ExponentialInSurfaceDistanceAwayFromWall) {
  const std::vector<Segment> walls{{Vec2(-5, 0), Vec2(5, 0)}, {Vec2(-5, 10), Vec2(5, 10)}};
  ObstacleForceParams params;  // sigma 0.8 m, range 2 m
  // 1.0 m above the lower wall, radius 0.25: exp(-0.75 / 0.8) straight up; upper wall out of range
  const Vec2 f = obstacle_force(Vec2(0, 1.0), 0.25, walls, params);
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(f.y(), std::exp(-0.75 / 0.8), 1e-12);
  // beyond the wall's end the force points away from its end point
  const Vec2 g = obstacle_force(Vec2(6, 1), 0.25, walls, params);
  const double d = std::sqrt(2.0);
  EXPECT_NEAR(g.x(), std::exp(-(d - 0.25) / 0.8) / d, 1e-12);
  EXPECT_NEAR(g.y(), std::exp(-(d - 0.25) / 0.8) / d, 1e-12);
}

}  // namespace
}  // namespace socnav::sim
