// Paired comparisons with the reference, methods of several training seeds and the
// closed-loop expert gap, on episodes whose numbers are worked out by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "socnav/core/error.h"
#include "socnav/eval/report.h"
#include "test_trajectories.h"

namespace socnav::eval {
namespace {

EpisodeMetrics episode(const std::string& policy, std::uint64_t seed, double min_dist, std::optional<double> time,
                       std::optional<double> gap = std::nullopt) {
  EpisodeMetrics m;
  m.policy = policy;
  m.scenario = "passing";
  m.seed = seed;
  m.min_dist_m = min_dist;
  m.outcome = time ? Outcome::ReachedGoal : Outcome::PedestrianCollision;
  m.travel_time_s = time;
  m.duration_s = time.value_or(3.0);
  m.expert_gap = gap;
  return m;
}

const PolicySummary& row(const std::vector<PolicySummary>& s, const std::string& policy) {
  for (const PolicySummary& x : s) {
    if (x.policy == policy) return x;
  }
  throw Error("no row " + policy);
}

TEST(ExpertGap, IsTheMeanDistanceBetweenTheActionAndTheExpertsLabel) {
  sim::Trajectory t = testing::robot_pass({testing::Mover{Vec2(5, 1), Vec2(0, 0)}});
  const std::size_t steps = t.frames.size() - 1;
  for (std::size_t k = 0; k < steps; ++k) {
    t.actions.push_back({1.0, 0.0});
    // half the steps the expert asks for (0.6, 0.3): 0.5 away (a 0.4-0.3-0.5 triangle)
    t.expert_actions.push_back(k % 2 ? std::array<double, 2>{0.6, 0.3} : std::array<double, 2>{1.0, 0.0});
  }
  const EpisodeMetrics m = compute_metrics(t, MetricsConfig{}, "gail");
  ASSERT_TRUE(m.expert_gap);
  EXPECT_NEAR(*m.expert_gap, 0.25, 1e-12);
  t.actions.clear();
  t.expert_actions.clear();
  EXPECT_FALSE(compute_metrics(t, MetricsConfig{}, "gail").expert_gap) << "no actions recorded, no gap";
}

TEST(Paired, DifferencesArePairedBySeedWithATInterval) {
  // gail keeps d more than bc on seeds 1-5: mean 0.15, std 0.05; t(0.975, 4) = 2.7764,
  // so the half-width is 2.7764 * 0.05 / sqrt(5) = 0.062082 and the interval excludes 0
  const double d[] = {0.1, 0.2, 0.1, 0.2, 0.15};
  std::vector<EpisodeMetrics> episodes;
  for (int s = 1; s <= 5; ++s) {
    // bc reaches the goal in 10 s except on seed 5; gail is 1 s faster where both do
    episodes.push_back(episode("bc", std::uint64_t(s), 1.0 + 0.1 * s, s == 5 ? std::nullopt : std::optional(10.0), 0.3));
    episodes.push_back(episode("gail", std::uint64_t(s), 1.0 + 0.1 * s + d[s - 1], 9.0, 0.2));
  }
  // an episode bc never ran pairs with nothing
  episodes.push_back(episode("gail", 99, 9.0, 1.0));
  const auto s = summarise(episodes, {"bc", "gail"}, {"passing"}, "bc");
  EXPECT_FALSE(row(s, "bc").paired) << "the reference is not compared with itself";
  const PairedComparison& p = *row(s, "gail").paired;
  EXPECT_EQ(p.unit, "episode seed");
  EXPECT_EQ(p.reference, "bc");
  EXPECT_EQ(p.min_dist_m.n, 5);
  EXPECT_NEAR(*p.min_dist_m.mean, 0.15, 1e-12);
  EXPECT_NEAR(*p.min_dist_m.ci95_half, 0.062082, 1e-5);
  EXPECT_EQ(verdict(p.min_dist_m), Verdict::More);
  EXPECT_EQ(p.travel_time_s.n, 4) << "seed 5: bc did not reach the goal";
  EXPECT_NEAR(*p.travel_time_s.mean, -1.0, 1e-12);
  EXPECT_EQ(verdict(p.travel_time_s), Verdict::Less) << "every pair 1 s faster: std 0, interval [-1, -1]";
  // success: +1 on seed 5, 0 elsewhere: mean 0.2, std sqrt(0.2) -> interval holds 0
  EXPECT_NEAR(*p.success.mean, 0.2, 1e-12);
  EXPECT_EQ(verdict(p.success), Verdict::Tie);
  EXPECT_EQ(p.expert_gap.n, 5);
  EXPECT_NEAR(*p.expert_gap.mean, -0.1, 1e-12);
}

TEST(Paired, AMethodIsComparedOverItsTrainingSeeds) {
  // three training seeds of bc and gail; gail's checkpoint k keeps `gain[k]` more than bc's
  // checkpoint of the same seed on every episode: 0.1, 0.3, 0.2 -> mean 0.2, std 0.1,
  // t(0.975, 2) = 4.3027, half-width 4.3027 * 0.1 / sqrt(3) = 0.248414: a tie
  const double gain[] = {0.1, 0.3, 0.2};
  std::vector<EpisodeMetrics> episodes;
  std::vector<std::string> policies;
  Method bc{"bc", {}, {"1", "2", "3"}}, gail{"gail", {}, {"1", "2", "3"}};
  for (int k = 0; k < 3; ++k) {
    bc.members.push_back("bc." + bc.labels[std::size_t(k)]);
    gail.members.push_back("gail." + gail.labels[std::size_t(k)]);
  }
  // gail's checkpoints listed in another order than bc's: labels pair them, not places
  const int gail_order[] = {2, 0, 1};
  std::vector<std::string> gail_members;
  for (int k : gail_order) gail_members.push_back(gail.members[std::size_t(k)]);
  std::vector<std::string> gail_labels;
  for (int k : gail_order) gail_labels.push_back(gail.labels[std::size_t(k)]);
  gail.members = gail_members;
  gail.labels = gail_labels;
  for (int k = 0; k < 3; ++k) {
    for (int s = 1; s <= 4; ++s) {
      const double bc_dist = 1.0 + 0.05 * s + 0.01 * k;
      episodes.push_back(episode(bc.members[std::size_t(k)], std::uint64_t(s), bc_dist, 10.0));
      episodes.push_back(episode("gail." + std::to_string(k + 1), std::uint64_t(s), bc_dist + gain[k],
                                 s == 1 && k == 0 ? std::nullopt : std::optional(10.0)));
    }
    policies.push_back(bc.members[std::size_t(k)]);
  }
  policies.insert(policies.end(), gail.members.begin(), gail.members.end());
  // the expert: one policy, set against each of bc's checkpoints in turn
  for (int s = 1; s <= 4; ++s) episodes.push_back(episode("expert", std::uint64_t(s), 0.9, 9.0));
  policies.push_back("expert");
  const auto s = summarise(episodes, policies, {"passing"}, "bc", {bc, gail});

  const PolicySummary& method = row(s, "gail");
  ASSERT_TRUE(method.training_seeds);
  EXPECT_EQ(method.episodes, 12) << "a method's row pools its checkpoints' episodes";
  EXPECT_EQ(method.training_seeds->success_rate.n, 3);
  // success per checkpoint: 0.75, 1, 1
  EXPECT_NEAR(*method.training_seeds->success_rate.mean, 2.75 / 3, 1e-12);
  const PairedComparison& p = *method.paired;
  EXPECT_EQ(p.unit, "training seed");
  EXPECT_EQ(p.min_dist_m.n, 3);
  EXPECT_NEAR(*p.min_dist_m.mean, 0.2, 1e-12);
  EXPECT_NEAR(*p.min_dist_m.ci95_half, 0.248414, 1e-5);
  EXPECT_EQ(verdict(p.min_dist_m), Verdict::Tie);
  // each checkpoint against bc's of its seed, by episode seed: gail.2 gains 0.3 on 4 pairs
  const PolicySummary& second = row(s, "gail.2");
  EXPECT_EQ(second.paired->unit, "episode seed");
  EXPECT_EQ(second.paired->min_dist_m.n, 4);
  EXPECT_NEAR(*second.paired->min_dist_m.mean, 0.3, 1e-12);
  EXPECT_FALSE(row(s, "bc.1").paired) << "the reference's own checkpoints";
  // the expert against each of bc's three: bc's mean over seeds 1-4 is 1.125 + 0.01 k
  const PairedComparison& e = *row(s, "expert").paired;
  EXPECT_EQ(e.unit, "training seed");
  EXPECT_EQ(e.min_dist_m.n, 3);
  EXPECT_NEAR(*e.min_dist_m.mean, 0.9 - 1.135, 1e-12);
  // the ratio: gail's pooled mean over bc's pooled mean
  EXPECT_NEAR(*method.min_dist_ratio, (1.135 + 0.2) / 1.135, 1e-12);
}

TEST(Paired, TheTablesCountOnlyScenariosWhoseIntervalExcludesZero) {
  std::vector<EpisodeSet> sets;
  for (const char* policy : {"bc", "gail"}) {
    for (const char* scenario : {"passing", "crossing"}) {
      EpisodeSet set{policy, scenario, {}};
      for (int s = 0; s < 4; ++s) {
        // gail passes 0.2 m + 0.01 s farther in passing; in crossing by 0.1, 0, 0.1, 0 (a tie)
        const double offset = std::string(policy) == "bc" ? 0.0
                              : std::string(scenario) == "passing" ? 0.2 + 0.01 * s
                                                                   : 0.1 * (s % 2 == 0);
        sim::Trajectory t = testing::robot_pass({testing::Mover{Vec2(5, 1 + offset + 0.05 * s), Vec2(0, 0)}});
        t.scenario = scenario;
        t.seed = std::uint64_t(s);
        set.trajectories.push_back(t);
      }
      sets.push_back(set);
    }
  }
  const Evaluation ev = evaluate(sets, MetricsConfig{});
  const std::vector<VerdictCount> counts = count_verdicts(ev, "min_dist_m");
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(counts[0].policy, "gail");
  EXPECT_EQ(counts[0].more, 1);
  EXPECT_EQ(counts[0].tie, 1);
  EXPECT_EQ(counts[0].less, 0);
  const std::string table = summary_table(ev);
  EXPECT_NE(table.find("gail: more distance than 'bc' in 1 of 2 scenarios, less in 0, tie in 1"), std::string::npos)
      << table;
  const nlohmann::json j = nlohmann::json::parse(summary_json(ev));
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["results"]["passing"]["gail"]["paired"]["verdicts"]["min_dist_m"], "more");
  EXPECT_EQ(j["results"]["crossing"]["gail"]["paired"]["verdicts"]["min_dist_m"], "tie");
  EXPECT_NEAR(j["results"]["passing"]["gail"]["paired"]["min_dist_m"]["mean"].get<double>(), 0.215, 1e-9);
  EXPECT_FALSE(j["results"]["passing"]["bc"].contains("paired"));
}

TEST(Paired, AMethodMustNameCheckpointsThatRan) {
  std::vector<EpisodeSet> sets = {{"bc", "passing", {testing::robot_pass({})}}};
  EXPECT_THROW(evaluate(sets, MetricsConfig{}, {{"gail", {"gail.1"}, {"1"}}}), Error);
  EXPECT_THROW(evaluate(sets, MetricsConfig{}, {{"bc", {"bc"}, {"1"}}}), Error) << "a method named as a policy";
}

}  // namespace
}  // namespace socnav::eval
