#include "socnav/crowds/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "socnav/crowds/social_force_predictor.h"
#include "socnav/sim/config.h"

namespace socnav::crowds {

using sim::parse_recording;
using sim::Recording;
namespace {

/// A recording of one person (id 1) at these positions, frames 0, 10, 20, ... except `skipped`.
Recording walker(const std::vector<Vec2>& positions_m, long skipped_frame = -1) {
  std::ostringstream text;
  for (std::size_t k = 0; k < positions_m.size(); ++k) {
    const long frame = 10 * static_cast<long>(k);
    if (frame != skipped_frame) text << frame << " 1 " << positions_m[k].x() << " " << positions_m[k].y() << "\n";
  }
  std::istringstream in(text.str());
  return parse_recording(in, "walker.txt");
}

/// 0.4 m a frame (1 m/s) along x for `frames` frames.
std::vector<Vec2> straight(int frames) {
  std::vector<Vec2> p;
  for (int k = 0; k < frames; ++k) p.emplace_back(0.4 * k, 0);
  return p;
}

PredictionScore constant_velocity(const Recording& r) { return score_predictor(r, predict_constant_velocity); }

TEST(Prediction, WindowsSlideByOneFrameOverConsecutiveFrames) {
  EXPECT_EQ(full_windows(walker(straight(19)), {}).size(), 0u);
  EXPECT_EQ(full_windows(walker(straight(20)), {}).size(), 1u);
  EXPECT_EQ(full_windows(walker(straight(22)), {}).size(), 3u);
  // a frame skipped at 100 leaves runs of 10 and 11 frames: neither holds 20
  EXPECT_EQ(full_windows(walker(straight(22), 100), {}).size(), 0u);
}

TEST(Prediction, ConstantVelocityIsExactOnAStraightWalker) {
  const PredictionScore s = constant_velocity(walker(straight(25)));
  EXPECT_EQ(s.windows, 6u);
  EXPECT_NEAR(s.ade_m, 0, 1e-12);
  EXPECT_NEAR(s.fde_m, 0, 1e-12);
}

TEST(Prediction, ConstantVelocityMissesATurnByTheHandComputedDistance) {
  // 8 frames along x to (2.8, 0), then a left turn: 0.4 m a frame along y. The prediction
  // goes on along x, so at the k-th predicted frame it is 0.4 k m off in x and in y:
  // 0.4 k sqrt(2) m; ADE = 0.4 sqrt(2) (1 + ... + 12) / 12 = 0.4 sqrt(2) 6.5, FDE = 0.4 sqrt(2) 12
  std::vector<Vec2> p = straight(8);
  for (int k = 1; k <= 12; ++k) p.emplace_back(2.8, 0.4 * k);
  const PredictionScore s = constant_velocity(walker(p));
  EXPECT_EQ(s.windows, 1u);
  EXPECT_NEAR(s.ade_m, 0.4 * std::sqrt(2.0) * 6.5, 1e-9);
  EXPECT_NEAR(s.fde_m, 0.4 * std::sqrt(2.0) * 12, 1e-9);
}

TEST(Prediction, NoWindowsScoreZero) {
  const PredictionScore s = constant_velocity(walker(straight(5)));
  EXPECT_EQ(s.windows, 0u);
  EXPECT_EQ(s.ade_m, 0);
  EXPECT_EQ(s.fde_m, 0);
}

TEST(Prediction, ScoreIsTheSameBitForBitOnAnyThreadCount) {
  // five walkers in one another's way, each turning its own way after its 8th frame
  std::ostringstream text;
  for (int id = 1; id <= 5; ++id) {
    for (int k = 0; k < 24; ++k) {
      const double turn_m = k < 8 ? 0 : 0.05 * (id - 3) * (k - 7) * (k - 7);
      text << 10 * k << " " << id << " " << 0.4 * k + 0.3 * id << " " << 0.5 * id + turn_m << "\n";
    }
  }
  std::istringstream in(text.str());
  const Recording r = parse_recording(in, "five.txt");
  const Predictor predictor = social_force_predictor(sim::load_sim_config(SOCNAV_CONFIGS_DIR "/sim/paper.yaml"));
  const PredictionScore one = score_predictor(r, predictor, {}, 1);
  ASSERT_EQ(one.windows, 25u);
  for (int threads : {2, 3, 8, 40}) {
    const PredictionScore many = score_predictor(r, predictor, {}, threads);
    EXPECT_EQ(many.windows, one.windows);
    EXPECT_EQ(many.ade_m, one.ade_m) << threads << " threads";
    EXPECT_EQ(many.fde_m, one.fde_m) << threads << " threads";
  }
}

const Predictor& paper_social_force() {
  static const Predictor predictor = social_force_predictor(sim::load_sim_config(SOCNAV_CONFIGS_DIR "/sim/paper.yaml"));
  return predictor;
}

// alone, the walker heads for its extrapolated goal at its observed speed: the desired
// force holds it at 1 m/s (0.8 v + k_des v dt = v), so it walks the straight line
TEST(SocialForcePrediction, LoneWalkerWalksOnStraight) {
  const PredictionScore s = score_predictor(walker(straight(25)), paper_social_force());
  EXPECT_EQ(s.windows, 6u);
  EXPECT_LT(s.ade_m, 0.05);
  EXPECT_LT(s.fde_m, 0.05);
}

/// The closest the path through `points_m` comes to `point_m`.
double closest_approach_m(const std::vector<Vec2>& points_m, const Vec2& point_m) {
  double closest_m = (points_m.front() - point_m).norm();
  for (std::size_t k = 1; k < points_m.size(); ++k) {
    closest_m = std::min(closest_m, distance_to(Segment{points_m[k - 1], points_m[k]}, point_m));
  }
  return closest_m;
}

// a person (id 2) stands 0.2 m beside the walker's line at x = 5 m, 2.2 m ahead of its
// last observed position: constant velocity passes them at 0.2 m, the social force
// steers the walker wider
TEST(SocialForcePrediction, WalkerSwervesAroundAStandingPerson) {
  const Vec2 standing_m(5.0, 0.2);
  std::ostringstream text;
  for (int k = 0; k < 20; ++k) {
    text << 10 * k << " 1 " << 0.4 * k << " 0\n" << 10 * k << " 2 " << standing_m.x() << " " << standing_m.y() << "\n";
  }
  std::istringstream in(text.str());
  const Recording r = parse_recording(in, "standing.txt");
  const PredictionTest test;
  const TrackWindow walker_window{0, 0};
  std::vector<Vec2> path_m{r.pedestrians[0].track[7].position_m};
  for (const Vec2& p : paper_social_force()(r, walker_window, test)) path_m.push_back(p);
  std::vector<Vec2> straight_m{r.pedestrians[0].track[7].position_m};
  for (const Vec2& p : predict_constant_velocity(r, walker_window, test)) straight_m.push_back(p);
  EXPECT_NEAR(closest_approach_m(straight_m, standing_m), 0.2, 1e-9);
  EXPECT_GT(closest_approach_m(path_m, standing_m), 0.4);
}

}  // namespace
}  // namespace socnav::crowds
