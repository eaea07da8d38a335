#include "socnav/crowds/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "error_of.h"
#include "socnav/core/text.h"
#include "socnav/sim/pedestrian_step.h"

namespace socnav::crowds {
namespace {

using sim::Recording;
using sim::SimConfig;
using socnav::testing::error_of;

const SimConfig& paper() {
  static const SimConfig sim = sim::load_sim_config(SOCNAV_CONFIGS_DIR "/sim/paper.yaml");
  return sim;
}

/// One walker's 20 frames: `observed_m` (8 frames), then the 12 that sim's own step walks from
/// them with `truth`, set up as the social-force predictor documents (its last observed
/// position and velocity, a goal 100 m ahead, the observed frames' mean speed), among people
/// standing at `standing_m`, at 0.1 s a step and 4 steps a frame.
std::vector<Vec2> walk_on(const std::vector<Vec2>& observed_m, const std::vector<Vec2>& standing_m,
                          const SimConfig& truth) {
  const double frame_s = sim::kFramePeriodS;
  double observed_path_m = 0;
  for (std::size_t k = 1; k < observed_m.size(); ++k) observed_path_m += (observed_m[k] - observed_m[k - 1]).norm();
  sim::AgentState walker;
  walker.position = observed_m.back();
  walker.velocity = (observed_m[7] - observed_m[6]) / frame_s;
  walker.heading = std::atan2(walker.velocity.y(), walker.velocity.x());
  walker.start = walker.position;
  walker.goal = walker.position + 100.0 * walker.velocity.normalized();
  walker.preferred_speed_mps = observed_path_m / (7 * frame_s);
  Vec2 facing = unit_from_angle(walker.heading);
  std::vector<sim::Body> standing;
  for (const Vec2& p : standing_m) standing.emplace_back(p, Vec2::Zero(), 0.0);
  const sim::SocialForceModel model(truth.social_force);

  std::vector<Vec2> path_m = observed_m;
  for (int step = 1; step <= 48; ++step) {
    sim::step_pedestrian(walker, facing, standing, model, truth.dynamics, frame_s / 4);
    if (step % 4 == 0) path_m.push_back(walker.position);
  }
  return path_m;
}

/// 8 observed frames from `from_m` along `direction`: 7 pieces, the first 6 at `speed_mps`,
/// the last at `last_speed_mps` (a walker speeding up or slowing down as the prediction starts).
std::vector<Vec2> observed(const Vec2& from_m, const Vec2& direction, double speed_mps, double last_speed_mps) {
  std::vector<Vec2> p{from_m};
  for (int k = 1; k < 8; ++k)
    p.push_back(p.back() + (k < 7 ? speed_mps : last_speed_mps) * sim::kFramePeriodS * direction);
  return p;
}

/// Rows `frame id x y` for each path (ids 1, 2, ...; frames 0, 10, 20, ...), read back.
Recording recording_of(const std::vector<std::vector<Vec2>>& paths) {
  std::ostringstream text;
  for (std::size_t id = 0; id < paths.size(); ++id) {
    for (std::size_t k = 0; k < paths[id].size(); ++k) {
      text << 10 * k << " " << id + 1 << " " << exact_number(paths[id][k].x()) << " " << exact_number(paths[id][k].y())
           << "\n";
    }
  }
  std::istringstream in(text.str());
  return sim::parse_recording(in, "synthetic.txt");
}

/// Walkers 50 m apart (none in another's 3 m range), speeding up or slowing down at their
/// last observed frame, walked on with `truth`'s k_des.
Recording changing_speeds(const SimConfig& truth) {
  const struct {
    double speed_mps, last_speed_mps, heading_rad;
  } walkers[] = {{1.2, 0.5, 0.0}, {1.0, 1.6, 1.0}, {1.4, 0.8, 2.5}, {0.9, 1.3, -2.0}};
  std::vector<std::vector<Vec2>> paths;
  for (const auto& w : walkers) {
    const Vec2 from_m(50.0 * static_cast<double>(paths.size()), 0);
    paths.push_back(
        walk_on(observed(from_m, unit_from_angle(w.heading_rad), w.speed_mps, w.last_speed_mps), {}, truth));
  }
  return recording_of(paths);
}

/// Walkers 50 m apart, each passing a person who stands beside its line (people who stand
/// are predicted exactly: they have no speed to walk at), walked on with `truth`.
Recording passing_standing_people(const SimConfig& truth) {
  const struct { double ahead_m, beside_m; } people[] = {{2.0, 0.3}, {3.0, -0.4}, {2.5, 0.8}, {1.5, -0.2}};
  std::vector<std::vector<Vec2>> paths;
  for (const auto& p : people) {
    const Vec2 from_m(0, 50.0 * static_cast<double>(paths.size()));
    const std::vector<Vec2> seen = observed(from_m, Vec2(1, 0), 1.2, 1.2);
    const Vec2 standing_m = seen.back() + Vec2(p.ahead_m, p.beside_m);
    paths.push_back(walk_on(seen, {standing_m}, truth));
    paths.emplace_back(20, standing_m);
  }
  return recording_of(paths);
}

CalibrationConfig fitting(const std::vector<std::string>& parameters) {
  CalibrationConfig c;
  c.parameters = parameters;
  return c;
}

TEST(Calibration, RecoversTheDesiredForceFactorTheWalkersWereMadeWith) {
  SimConfig truth = paper();
  truth.dynamics.k_des = 1.0;
  const Recording r = changing_speeds(truth);
  const CalibrationResult fit = calibrate({&r}, paper(), fitting({"dynamics.k_des"}));
  EXPECT_NEAR(fit.fitted.dynamics.k_des, 1.0, 0.01);
  // from paper's k_des of 2 the walkers that slowed down speed up again
  EXPECT_GT(fit.start_ade_m, 0.1);
  EXPECT_LT(fit.fitted_ade_m, 0.002);
  EXPECT_LE(fit.evaluations, CalibrationConfig{}.max_evaluations);
}

TEST(Calibration, RecoversLambdaFromWalkersPassingStandingPeople) {
  SimConfig truth = paper();
  truth.social_force.lambda = 1.0;
  const Recording r = passing_standing_people(truth);
  const CalibrationResult fit = calibrate({&r}, paper(), fitting({"social_force.lambda"}));
  EXPECT_NEAR(fit.fitted.social_force.lambda, 1.0, 0.02);
  EXPECT_GT(fit.start_ade_m, 10 * fit.fitted_ade_m);
  // the parameters not fitted keep the start's values
  EXPECT_EQ(fit.fitted.social_force.gamma, paper().social_force.gamma);
  EXPECT_EQ(fit.fitted.dynamics.k_des, paper().dynamics.k_des);
}

TEST(Calibration, IsTheSameForAnyThreadCountAndRun) {
  SimConfig truth = paper();
  truth.dynamics.k_soc = 6.0;
  const Recording r = passing_standing_people(truth);
  CalibrationConfig config = fitting({"dynamics.k_soc", "social_force.gamma"});
  config.max_evaluations = 40;
  const CalibrationResult one = calibrate({&r}, paper(), config);
  config.threads = 3;
  const CalibrationResult three = calibrate({&r}, paper(), config);
  EXPECT_EQ(one.fitted.dynamics.k_soc, three.fitted.dynamics.k_soc);
  EXPECT_EQ(one.fitted.social_force.gamma, three.fitted.social_force.gamma);
  EXPECT_EQ(one.fitted_ade_m, three.fitted_ade_m);
  EXPECT_EQ(one.evaluations, three.evaluations);
}

TEST(Calibration, ReportsProgressEveryNEvaluationsWithinTheBudget) {
  SimConfig truth = paper();
  truth.dynamics.k_des = 1.0;
  const Recording r = changing_speeds(truth);
  CalibrationConfig config = fitting({"dynamics.k_des", "dynamics.velocity_retention"});
  config.max_evaluations = 12;
  config.progress_every = 5;
  std::vector<CalibrationProgress> seen;
  const CalibrationResult fit =
      calibrate({&r}, paper(), config, [&](const CalibrationProgress& p) { seen.push_back(p); });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].evaluations, 5);
  EXPECT_EQ(seen[1].evaluations, 10);
  EXPECT_LE(seen[1].best_ade_m, seen[0].best_ade_m);
  EXPECT_LE(seen[1].best_ade_m, seen[1].ade_m);
  EXPECT_EQ(fit.evaluations, 12);
  EXPECT_EQ(fit.stopped_because, "the budget of 12 evaluations is spent");
}

TEST(Calibration, StartsFromTheStartsValues) {
  SimConfig truth = paper();
  truth.dynamics.k_des = 1.0;
  const Recording r = changing_speeds(truth);
  CalibrationConfig config = fitting({"dynamics.k_des"});
  config.max_evaluations = 1;
  const CalibrationResult fit = calibrate({&r}, paper(), config);
  EXPECT_EQ(fit.fitted.dynamics.k_des, paper().dynamics.k_des);
  EXPECT_EQ(fit.fitted_ade_m, fit.start_ade_m);
}

TEST(Calibration, FittedValuesAreRoundedForThePreset) {
  SimConfig truth = paper();
  truth.dynamics.k_des = 1.23456;
  const Recording r = changing_speeds(truth);
  CalibrationConfig config = fitting({"dynamics.k_des"});
  config.significant_digits = 3;
  const double k_des = calibrate({&r}, paper(), config).fitted.dynamics.k_des;
  EXPECT_EQ(exact_number(k_des).size(), 4u) << exact_number(k_des);
  EXPECT_NEAR(k_des, 1.23, 0.011);
}

TEST(Calibration, ScenesWeighEquallyWhateverTheirWindows) {
  // one scene of 6 windows predicted exactly (a straight walker), one of 1 window missed
  // by 0.4 k sqrt(2) m at its k-th frame (a left turn): ADE 0.4 sqrt(2) 6.5 m; the mean
  // of the two scenes is half that, not a seventh
  std::vector<Vec2> straight, turning;
  for (int k = 0; k < 25; ++k) straight.emplace_back(0.4 * k, 0);
  for (int k = 0; k < 8; ++k) turning.emplace_back(0.4 * k, 0);
  for (int k = 1; k <= 12; ++k) turning.emplace_back(2.8, 0.4 * k);
  const Recording a = recording_of({straight}), b = recording_of({turning});
  EXPECT_NEAR(mean_scene_ade_m({&a, &b}, predict_constant_velocity), 0.4 * std::sqrt(2.0) * 6.5 / 2, 1e-9);
}

TEST(Calibration, BadInputsAreErrorsThatSayWhatIsWrong) {
  const Recording r = changing_speeds(paper());
  EXPECT_EQ(error_of([&] { calibrate({&r}, paper(), fitting({"dynamics.k_de"})); }),
            "calibration: unknown parameter dynamics.k_de (did you mean dynamics.k_des?)");
  EXPECT_EQ(error_of([&] {
              calibrate({&r}, paper(), fitting({"dynamics.k_des", "dynamics.k_des"}));
            }),
            "calibration: parameter dynamics.k_des is named twice");
  EXPECT_EQ(error_of([&] { calibrate({}, paper(), fitting({"dynamics.k_des"})); }), "calibration: no training scene");
  SimConfig fast = paper();
  fast.dynamics.k_soc = 50;
  EXPECT_EQ(error_of([&] { calibrate({&r}, fast, fitting({"dynamics.k_soc"})); }),
            "calibration: the start's dynamics.k_soc = 50 is outside the bounds [0, 30]");
  const Recording short_walk = recording_of({std::vector<Vec2>(19, Vec2::Zero())});
  EXPECT_EQ(error_of([&] {
              calibrate({&r, &short_walk}, paper(), fitting({"dynamics.k_des"}));
            }),
            "synthetic.txt: no person is seen for 20 consecutive frames: nothing to calibrate on");
}

}  // namespace
}  // namespace socnav::crowds
