// Collecting a small data set: quotas, splits by episode, determinism across thread
// counts, and interrupt-and-resume.

#include "socnav/collect/collector.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "same_pairs.h"
#include "socnav/core/error.h"
#include "socnav/data/dataset.h"

namespace socnav::collect {
namespace {

namespace fs = std::filesystem;

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

CollectConfig small(int threads = 2) {
  CollectConfig c;
  c.scenarios = {"passing", "group_passing_out", "group_crossing"};
  c.pairs = 300;
  c.eval_pairs = 60;
  c.eval_every_episodes = 2;
  c.record_every_steps = 3;
  c.threads = threads;
  c.source = "test config";
  return c;
}

std::string temp_path(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("socnav_collect_" + name + ".h5");
  fs::remove(p);
  fs::remove(p.string() + ".partial");
  return p.string();
}

TEST(Collect, QuotasPerScenarioAndSplitByWholeEpisodes) {
  const std::string path = temp_path("quotas");
  const CollectSummary s = collect(small(), kPaths, path);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.pairs, 300);
  EXPECT_FALSE(fs::exists(path + ".partial"));
  const data::DatasetReader reader(path);
  ASSERT_EQ(reader.size(), 300);
  EXPECT_EQ(reader.shape().width, 80);
  EXPECT_EQ(reader.shape().height, 50);
  EXPECT_EQ(reader.attributes().at("scenario_names"), "passing,group_passing_out,group_crossing");
  const auto c = reader.columns();
  std::map<std::pair<int, int>, int> counts;
  std::map<int, std::set<int>> splits_of_episode;
  std::set<int> perspectives;
  for (std::size_t i = 0; i < c.scenario.size(); ++i) {
    ++counts[{c.scenario[i], c.split[i]}];
    splits_of_episode[c.episode[i]].insert(c.split[i]);
    perspectives.insert(c.perspective[i]);
    EXPECT_EQ(c.step[i] % 3, 0);
  }
  for (int sc = 0; sc < 3; ++sc) {
    EXPECT_EQ((counts[{sc, int(data::Split::Train)}]), 80) << sc;
    EXPECT_EQ((counts[{sc, int(data::Split::Eval)}]), 20) << sc;
  }
  for (const auto& [episode, splits] : splits_of_episode) EXPECT_EQ(splits.size(), 1u) << "episode " << episode;
  EXPECT_EQ(perspectives.size(), 2u);
  // the images show something, and nothing beyond the camera's range
  data::Sample sample;
  reader.read(0, sample);
  int seen = 0;
  for (const float z : sample.depth) {
    EXPECT_TRUE(z == 0.0f || (z >= 0.05f && z <= 3.5f));
    seen += z > 0.0f;
  }
  EXPECT_GT(seen, 100);
}

TEST(Collect, SameDataForAnyThreadCount) {
  const std::string one = temp_path("t1"), two = temp_path("t2");
  collect(small(1), kPaths, one);
  collect(small(2), kPaths, two);
  socnav::testing::expect_same_pairs(one, two);
}

TEST(Collect, InterruptAndResumeEqualsUninterruptedRun) {
  const std::string whole = temp_path("whole"), resumed = temp_path("resumed");
  collect(small(), kPaths, whole);
  CollectOptions interrupt;
  int episodes = 0;
  interrupt.should_stop = [&] { return ++episodes == 3; };
  const CollectSummary first = collect(small(), kPaths, resumed, interrupt);
  EXPECT_FALSE(first.complete);
  EXPECT_FALSE(fs::exists(resumed));
  EXPECT_TRUE(fs::exists(resumed + ".partial"));
  CollectOptions resume;
  resume.resume = true;
  const CollectSummary second = collect(small(), kPaths, resumed, resume);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.pairs, 300);
  socnav::testing::expect_same_pairs(whole, resumed);
}

TEST(Collect, ResumingWithAnotherConfigurationFails) {
  const std::string path = temp_path("mismatch");
  CollectOptions interrupt;
  interrupt.should_stop = [] { return true; };
  collect(small(), kPaths, path, interrupt);
  CollectConfig other = small();
  other.source = "another config";
  CollectOptions resume;
  resume.resume = true;
  EXPECT_THROW(collect(other, kPaths, path, resume), Error);
}

// The passing scenario with its robot goal moved onto the robot's start.
std::string scenario_starting_at_goal() {
  const fs::path p = fs::temp_directory_path() / "socnav_collect_at_goal.yaml";
  std::ofstream(p) << "name: at_goal\ndescription: the robot starts on its goal\ntimeout_s: 30\n"
                      "layout: {walls: [[-9, -2, 9, -2], [-9, 2, 9, 2]]}\n"
                      "robot: {platform: sim_agent, start: {x: -5, y: 0, heading_deg: 0}, goal: {x: -5.1, y: 0}}\n"
                      "pedestrians:\n  - {start: {x: 4, y: 0, heading_deg: 180}, goal: {x: -8, y: 0}, speed_mps: 1.2}\n"
                      "test_seeds: [1]\n";
  return p.string();
}

TEST(Collect, AnEpisodeOverAtItsFirstStepIsAScenarioErrorNotAHang) {
  CollectConfig c = small();
  c.scenarios = {"passing", scenario_starting_at_goal()};
  const std::string path = temp_path("at_goal");
  try {
    collect(c, kPaths, path);
    FAIL() << "collected from a scenario whose episodes end at step 0";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenario 'at_goal' seed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("would end at step 0"), std::string::npos) << e.what();
  }
}

TEST(Collect, TheEpisodeThatFillsAQuotaIsThinnedEvenlyNotCutShort) {
  // 80 training and 20 held-out pairs per scenario, fewer than one episode's frames
  CollectConfig c = small();
  c.record_every_steps = 1;
  const std::string path = temp_path("thinned");
  collect(c, kPaths, path);
  const auto cols = data::DatasetReader(path).columns();
  std::map<int, int> last_step;  // episode -> last recorded step
  for (std::size_t i = 0; i < cols.episode.size(); ++i) {
    last_step[cols.episode[i]] = std::max(last_step[cols.episode[i]], cols.step[i]);
  }
  // every episode's frames reach past the passing encounter (the expert needs about 8.6 s
  // in passing, and meets the pedestrian half way): a cut episode would stop at step 39
  for (const auto& [episode, step] : last_step) EXPECT_GT(step, 60) << "episode " << episode;
}

TEST(Collect, ResumeComparesMeaningNotTextAndNamesWhatDiffers) {
  const std::string path = temp_path("semantic");
  CollectConfig c = small();
  c.source = "seed: 2018\npairs: 300\nthreads: 2\n";
  CollectOptions interrupt;
  interrupt.should_stop = [] { return true; };
  collect(c, kPaths, path, interrupt);
  CollectOptions resume;
  resume.resume = true;
  CollectConfig changed = c;
  changed.source = "# the same run\nseed: 7\npairs: 300\nthreads: 2\n";
  try {
    collect(changed, kPaths, path, resume);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("collect_config seed = 2018, but the given configuration has 7"),
              std::string::npos)
        << e.what();
  }
  CollectConfig commented = c;
  commented.source = "# a comment and another thread count change nothing\nseed: 2018\npairs: 300.0\nthreads: 1\n";
  EXPECT_TRUE(collect(commented, kPaths, path, resume).complete);
}

TEST(Collect, OnlyAFinishedDataSetIsComplete) {
  const std::string path = temp_path("complete");
  CollectOptions interrupt;
  interrupt.should_stop = [] { return true; };
  collect(small(), kPaths, path, interrupt);
  EXPECT_FALSE(data::DatasetReader(path + ".partial").complete());
  CollectOptions resume;
  resume.resume = true;
  collect(small(), kPaths, path, resume);
  EXPECT_TRUE(data::DatasetReader(path).complete());
}

TEST(Collect, DartNoiseMovesTheRobotButNeverTheLabels) {
  CollectConfig clean = small(), noisy = small();
  // quotas of several whole episodes each, so that every episode's step 0 is kept
  clean.record_every_steps = noisy.record_every_steps = 1;
  clean.pairs = noisy.pairs = 2400;
  clean.eval_pairs = noisy.eval_pairs = 300;
  noisy.expert_noise_std = 0.3;
  const std::string a = temp_path("dart_off"), b = temp_path("dart_on");
  collect(clean, kPaths, a);
  collect(noisy, kPaths, b);
  // the robot's rows by (episode, step): the two runs thin their quota-filling episodes differently
  auto robot_rows = [](const std::string& path) {
    const auto c = data::DatasetReader(path).columns();
    std::map<std::pair<int, int>, std::pair<std::array<float, 2>, std::array<float, 2>>> rows;
    for (std::size_t i = 0; i < c.step.size(); ++i) {
      if (c.perspective[i] == 0) rows[{c.episode[i], c.step[i]}] = {c.action[i], c.position[i]};
    }
    return rows;
  };
  const auto x = robot_rows(a), y = robot_rows(b);
  int first_steps = 0, moved = 0, later = 0;
  for (const auto& [key, row] : x) {
    const auto other = y.find(key);
    if (other == y.end()) continue;
    if (key.second == 0) {
      // the same state before any noise acted: the same expert label
      EXPECT_EQ(row.first, other->second.first) << "episode " << key.first;
      ++first_steps;
    } else if (key.second >= 20) {
      ++later;
      moved += row.second != other->second.second;
    }
  }
  EXPECT_GE(first_steps, 3);
  ASSERT_GT(later, 20);
  EXPECT_EQ(moved, later) << "the noise changes where the robot goes";
}

TEST(Collect, ConfigErrorsNameFileAndKey) {
  const fs::path p = fs::temp_directory_path() / "socnav_collect_bad.yaml";
  {
    std::ofstream out(p);
    out << "scenarios: [passing]\nseed: 1\npairs: 100\neval_pairs: 100\neval_every_episodes: 5\n"
           "record_every_steps: 1\npedestrian_perspectives: 1\nthreads: 2\n";
  }
  try {
    load_collect_config(p.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eval_pairs = 100 is outside the allowed range [0, 99]"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(load_collect_config(std::string(SOCNAV_CONFIGS_DIR) + "/collect/paper.yaml"));
}

// a real crowd's people enter and leave, and some stand: the pedestrian cameras are only those
// of walkers while they are in the scene, never a slot waiting offstage, and every label is
// a fraction of its walker's speed
TEST(Collect, ARealCrowdsPedestrianFramesAreOfWalkersInTheScene) {
  CollectConfig c = small();
  c.scenarios = {"crowd_hotel"};
  c.pedestrian_perspectives = 3;
  const std::string path = temp_path("real_crowd");
  ASSERT_TRUE(collect(c, kPaths, path).complete);
  const auto cols = data::DatasetReader(path).columns();
  int pedestrian_frames = 0;
  for (std::size_t i = 0; i < cols.position.size(); ++i) {
    EXPECT_LT(std::abs(cols.position[i][0]), 1e5) << "row " << i << " is of someone offstage";
    EXPECT_LE(std::hypot(cols.action[i][0], cols.action[i][1]), 1.0 + 1e-6) << "row " << i;
    pedestrian_frames += cols.perspective[i] != 0;
  }
  EXPECT_GT(pedestrian_frames, 0);
}

}  // namespace
}  // namespace socnav::collect
