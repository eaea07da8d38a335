// Behavior cloning on a tiny synthetic data set: it learns, the schedule is applied, an
// interrupted run resumes to exactly the result of an uninterrupted one, and a run folder
// or data set that should not be used is refused.

#include "socnav/learn/behavior_cloning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "error_of.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/learn/checkpoint.h"
#include "tiny_dataset.h"

namespace socnav::learn {
namespace {

namespace fs = std::filesystem;

BcConfig tiny_config(int epochs) {
  BcConfig c;
  c.model.stem_channels = 8;
  c.model.stream_channels = 8;
  c.model.hidden = 32;
  c.learning_rate = 1e-3;
  c.epochs = epochs;
  c.batch_size = 16;
  c.threads = 1;
  c.chunk_size = 8;
  c.checkpoint_every_epochs = 1;
  return c;
}

using socnav::testing::error_of;

BcOptions resuming() {
  BcOptions o;
  o.resume = true;
  return o;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_bc_" + name);
  fs::remove_all(dir);
  return dir.string();
}

bool same_parameters(const std::string& a, const std::string& b) {
  Generator ga = load_generator(a), gb = load_generator(b);
  const auto pa = ga->parameters(), pb = gb->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (!torch::equal(pa[i], pb[i])) return false;
  }
  return true;
}

TEST(BehaviorCloning, LearningRateDecaysByStepsOfTwentyEpochs) {
  const BcConfig c;  // 1e-4, x0.9 every 20 epochs
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 0), 1e-4);
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 19), 1e-4);
  EXPECT_NEAR(learning_rate_at(c, 20), 1e-4 * 0.9, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 39), 1e-4 * 0.9, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 40), 1e-4 * 0.81, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 199), 1e-4 * std::pow(0.9, 9), 1e-18);
}

// With the rate decayed to zero after the first epoch, later epochs must not move the
// weights: the schedule reaches the optimizer.
TEST(BehaviorCloning, ScheduleReachesTheOptimizer) {
  const std::string data = testing::write_tiny_dataset("schedule", 8, 8);
  BcConfig c = tiny_config(3);
  c.decay_every_epochs = 1;
  c.decay_factor = 0.0;
  const std::string dir = fresh_dir("schedule");
  const BcSummary s = train_bc(c, data, dir);
  EXPECT_EQ(s.history[1].learning_rate, 0.0);
  EXPECT_TRUE(same_parameters(dir + "/epoch_0001.pt", dir + "/epoch_0003.pt"));
  EXPECT_NE(s.history[0].train_total.mean, s.history[2].train_total.mean);  // the first epoch did learn
}

// learning_rate 1.0 (which the config allows) made the model output NaN on the paper's
// data set, train-bc printed its losses as "n/a" and exited 0. Here a rate that overflows
// the weights in the first step: training stops, says where and what to change, and
// writes no checkpoint of the broken weights
TEST(BehaviorCloning, ADivergingTrainingStopsNamingEpochAndBatchAndWritesNoBrokenCheckpoint) {
  const std::string data = testing::write_tiny_dataset("diverge", 8, 8);
  BcConfig c = tiny_config(3);
  c.learning_rate = 1e30;
  const std::string dir = fresh_dir("diverge");
  const std::string e = error_of([&] { train_bc(c, data, dir); });
  EXPECT_NE(e.find("train-bc: the training diverged in epoch 1, batch "), std::string::npos) << e;
  EXPECT_NE(e.find("is not finite (NaN or inf); lower optimizer.learning_rate (1e+30) and train again; no checkpoint "
                   "was written"),
            std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(dir + "/last.pt"));
  EXPECT_FALSE(fs::exists(dir + "/best.pt"));
}

TEST(BehaviorCloning, BothTasksLossesFallTenfoldAndHeldOutFalls) {
  const std::string data = testing::write_tiny_dataset("learn");
  const std::string dir = fresh_dir("learn");
  const BcSummary s = train_bc(tiny_config(30), data, dir);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.train_pairs, 15 * 12);
  EXPECT_EQ(s.eval_pairs, 5 * 12);
  const EpochMetrics &first = s.history.front(), &last = s.history.back();
  EXPECT_LT(last.train_action.mean, first.train_action.mean / 10) << first.train_action.mean;
  EXPECT_LT(last.train_social_force.mean, first.train_social_force.mean / 10) << first.train_social_force.mean;
  EXPECT_LT(last.eval_total.mean, first.eval_total.mean / 2);
  EXPECT_GT(last.train_action.std, 0.0);
  // the run folder has what a user looks for
  for (const char* f : {"metrics.csv", "last.pt", "best.pt", "config.yaml", "epoch_0030.pt"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  EXPECT_THROW(train_bc(tiny_config(30), data, dir), Error) << "a second run must not overwrite the first";
}

// Stopped in the middle of epoch 2 with 2 threads and resumed with 1: the same
// parameters and epoch statistics, bit for bit, as one uninterrupted run on 1 thread.
TEST(BehaviorCloning, ResumeMidEpochOnAnotherThreadCountEqualsUninterruptedRun) {
  const std::string data = testing::write_tiny_dataset("resume", 8, 10);  // 60 train pairs: 4 batches
  const std::string whole = fresh_dir("whole"), split = fresh_dir("split");
  const BcSummary a = train_bc(tiny_config(3), data, whole);
  BcConfig two_threads = tiny_config(3);
  two_threads.threads = 2;
  BcOptions stop;
  int polls = 0;
  // polled after batches 1-3 and at the end of epoch 1, then after batch 1 and 2 of epoch 2
  stop.should_stop = [&] { return ++polls == 6; };
  const BcSummary b1 = train_bc(two_threads, data, split, stop);
  EXPECT_FALSE(b1.complete);
  EXPECT_EQ(b1.history.size(), 1u);
  EXPECT_EQ(b1.stopped_epochs, 1);
  EXPECT_EQ(b1.stopped_batch, 2);
  EXPECT_EQ(b1.batches_per_epoch, 4);
  const BcSummary b2 = train_bc(tiny_config(3), data, split, resuming());
  ASSERT_TRUE(b2.complete);
  ASSERT_EQ(b2.history.size(), 3u);
  EXPECT_TRUE(same_parameters(whole + "/last.pt", split + "/last.pt"));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.history[i].train_total.mean, b2.history[i].train_total.mean) << i;
    EXPECT_EQ(a.history[i].train_total.std, b2.history[i].train_total.std) << i;
    EXPECT_EQ(a.history[i].eval_total.mean, b2.history[i].eval_total.mean) << i;
  }
  EXPECT_EQ(a.best_epoch, b2.best_epoch);
}

// A finished 2-epoch run given 3 epochs goes on to what a 3-epoch run gives.
TEST(BehaviorCloning, MoreEpochsExtendAFinishedRunAndFewerAreRefused) {
  const std::string data = testing::write_tiny_dataset("extend", 8, 8);
  const std::string whole = fresh_dir("extend_whole"), dir = fresh_dir("extend");
  train_bc(tiny_config(3), data, whole);
  train_bc(tiny_config(2), data, dir);
  const BcSummary s = train_bc(tiny_config(3), data, dir, resuming());
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.history.size(), 3u);
  EXPECT_TRUE(same_parameters(whole + "/last.pt", dir + "/last.pt"));
  EXPECT_EQ(error_of([&] { train_bc(tiny_config(2), data, dir, resuming()); }),
            dir + "/last.pt: cannot resume: epochs is 2 in the given config, but the run has done 3 already");
}

TEST(BehaviorCloning, ResumeNamesTheChangedValueAndIgnoresComments) {
  const std::string data = testing::write_tiny_dataset("refuse", 8, 8);
  const std::string dir = fresh_dir("refuse");
  BcConfig c = tiny_config(1);
  c.source = bc_config_yaml(c);
  train_bc(c, data, dir);
  BcConfig other = c;
  other.learning_rate = 5e-4;
  other.source = bc_config_yaml(other);
  EXPECT_EQ(error_of([&] { train_bc(other, data, dir, resuming()); }),
            dir +
                "/last.pt: the run was made with another config (optimizer.learning_rate: 0.001 there, 0.0005 now); "
                "only epochs, threads and checkpoint_every_epochs may change on --resume");
  // a comment, other formatting and another thread count change nothing
  BcConfig same = c;
  same.epochs = 2;
  same.threads = 2;
  same.source = "# edited\n" + bc_config_yaml(same) + "# end\n";
  EXPECT_TRUE(train_bc(same, data, dir, resuming()).complete);
  const std::string other_data = testing::write_tiny_dataset("refuse2", 8, 9);
  EXPECT_NE(error_of([&] { train_bc(same, other_data, dir, resuming()); }).find("another data set"), std::string::npos);
}

TEST(BehaviorCloning, ConfigRoundTripsThroughYaml) {
  BcConfig c = tiny_config(7);
  c.learning_rate = 0.1;
  c.decay_factor = 0.3;
  c.seed = 12345;
  c.chunk_size = 24;
  const BcConfig back = parse_bc_config(bc_config_yaml(c), "test");
  EXPECT_NO_THROW(check_resumable("last.pt", bc_config_yaml(c), bc_config_yaml(back), back.epochs, 0, false));
  EXPECT_EQ(back.learning_rate, 0.1);
  EXPECT_EQ(back.decay_factor, 0.3);
  EXPECT_EQ(back.seed, 12345u);
  EXPECT_EQ(back.chunk_size, 24);
  EXPECT_EQ(back.epochs, 7);
}

// A folder with best.pt and metrics.csv but no last.pt is still another run's folder, one
// that stopped before its first checkpoint: only --force works, and both messages say so.
TEST(BehaviorCloning, FolderWithRunFilesIsRefusedUnlessForced) {
  const std::string data = testing::write_tiny_dataset("folder", 8, 8);
  const std::string dir = fresh_dir("folder");
  fs::create_directories(dir);
  write_file_atomically(dir + "/best.pt", "old");
  write_file_atomically(dir + "/metrics.csv", "old");
  write_file_atomically(dir + "/notes.txt", "the user's");
  EXPECT_EQ(error_of([&] { train_bc(tiny_config(1), data, dir); }),
            dir +
                " already holds a run (best.pt, metrics.csv, notes.txt): it stopped before its first checkpoint; add "
                "--force to start over, or choose another --out");
  EXPECT_EQ(error_of([&] { train_bc(tiny_config(1), data, dir, resuming()); }),
            dir +
                ": the run there stopped before its first checkpoint (no last.pt): add --force instead of --resume "
                "to start it over");
  BcOptions force;
  force.force = true;
  EXPECT_TRUE(train_bc(tiny_config(1), data, dir, force).complete);
  EXPECT_EQ(read_checkpoint_meta(dir + "/best.pt").epoch, 1) << "best.pt is this run's";
  EXPECT_EQ(read_file(dir + "/notes.txt"), "the user's") << "files that are not the run's stay";
}

TEST(BehaviorCloning, FolderLockedByAnotherWriterIsRefused) {
  const std::string data = testing::write_tiny_dataset("locked", 8, 8);
  const std::string dir = fresh_dir("locked");
  const OutputLock other(dir, OutputLock::Target::Folder);
  EXPECT_NE(error_of([&] { train_bc(tiny_config(1), data, dir); }).find("being written by another process"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/last.pt"));
}

TEST(BehaviorCloning, UnfinishedCollectionIsRefused) {
  const std::string partial = testing::write_unfinished_tiny_dataset("unfinished");
  const std::string message = error_of([&] { train_bc(tiny_config(1), partial, fresh_dir("unfinished")); });
  EXPECT_EQ(message.rfind(partial + ": an unfinished collection", 0), 0u) << message;
  EXPECT_NE(message.find("socnav collect"), std::string::npos) << message;
  EXPECT_NE(message.find("--resume"), std::string::npos) << message;
}

// 3 episodes: none is held out (every 4th is).
TEST(BehaviorCloning, WithNothingHeldOutLossesAreNaNAndBestFollowsTrainingLoss) {
  const std::string data = testing::write_tiny_dataset("noeval", 3, 8);
  const std::string dir = fresh_dir("noeval");
  BcStart start;
  BcOptions o;
  o.on_start = [&](const BcStart& s) { start = s; };
  const BcSummary s = train_bc(tiny_config(3), data, dir, o);
  EXPECT_EQ(start.eval_pairs, 0);
  EXPECT_EQ(start.train_pairs, 24);
  int lowest = 0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(s.history[std::size_t(i)].eval_total.mean));
    if (s.history[std::size_t(i)].train_total.mean < s.history[std::size_t(lowest)].train_total.mean) lowest = i;
  }
  EXPECT_EQ(s.best_epoch, lowest + 1);
  EXPECT_EQ(s.best_eval_total, s.history[std::size_t(lowest)].train_total.mean);
  // metrics.csv: the six held-out columns (9th to 14th) are empty
  std::istringstream csv(read_file(dir + "/metrics.csv"));
  std::string line;
  std::getline(csv, line);
  std::getline(csv, line);
  std::vector<std::string> fields;
  std::stringstream row(line);
  for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
  ASSERT_EQ(fields.size(), 15u) << line;
  for (std::size_t i = 8; i < 14; ++i) EXPECT_EQ(fields[i], "") << i;
  EXPECT_NE(fields[6], "");
}

// 10 slow batches (warm-up), then 40 fast ones: the rate is that of the fast ones.
TEST(BehaviorCloning, ThroughputFollowsRecentBatches) {
  ThroughputMeter meter(32);
  EXPECT_EQ(meter.samples_per_s(), 0.0);
  for (int i = 0; i < 10; ++i) meter.add(64, 1.0);
  EXPECT_DOUBLE_EQ(meter.samples_per_s(), 64.0);
  for (int i = 0; i < 40; ++i) meter.add(64, 0.1);
  EXPECT_NEAR(meter.samples_per_s(), 640.0, 1e-9);
}

// Progress comes after every batch, with the batch count of the epoch.
TEST(BehaviorCloning, ReportsProgressWithinTheEpoch) {
  const std::string data = testing::write_tiny_dataset("progress", 8, 10);  // 60 train pairs, 4 batches
  std::vector<BcProgress> seen;
  BcOptions o;
  o.on_batch = [&](const BcProgress& p) { seen.push_back(p); };
  train_bc(tiny_config(2), data, fresh_dir("progress"), o);
  ASSERT_EQ(seen.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(seen[i].epoch, int(i / 4) + 1);
    EXPECT_EQ(seen[i].batch, std::int64_t(i % 4) + 1);
    EXPECT_EQ(seen[i].batches, 4);
    EXPECT_GT(seen[i].samples_per_s, 0.0);
  }
  EXPECT_GT(seen[0].seconds_left, 0.0);
}

TEST(BehaviorCloning, ConfigFilesLoadAndBadValuesAreNamed) {
  const BcConfig paper = load_bc_config(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_paper.yaml");
  EXPECT_EQ(paper.epochs, 200);
  EXPECT_DOUBLE_EQ(paper.learning_rate, 1e-4);
  EXPECT_EQ(paper.decay_every_epochs, 20);
  EXPECT_DOUBLE_EQ(paper.decay_factor, 0.9);
  EXPECT_NO_THROW(load_bc_config(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_quick.yaml"));
  std::string text = read_file(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_paper.yaml");
  text.replace(text.find("learning_rate: 1.0e-4"), 21, "learning_rate: 5");
  const std::string bad = (fs::temp_directory_path() / "socnav_bc_bad.yaml").string();
  write_file_atomically(bad, text);
  try {
    load_bc_config(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": optimizer.learning_rate = 5 is outside the allowed range [1e-09, 1]");
  }
}

}  // namespace
}  // namespace socnav::learn
