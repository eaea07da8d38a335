// A full disk in the middle of a training run, after checkpoints were written: train-bc
// and train-gail stop in one line, keep the last checkpoint that was complete, and
// `--resume` on a disk with room ends exactly where a run that never failed ends. So does
// `--resume` after a SIGKILL at a random moment.
//
// last.pt has one size for every epoch or iteration, so a file size limit that stops a
// later checkpoint would stop the first as well: the run is made in two parts, the first
// with room, the second resumed under the limit with more epochs (which --resume allows).

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;
using socnav::testing::CommandRun;
using socnav::testing::socnav;

class FullDiskResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("socnav_full_disk_resume_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("collect.yaml",
          "scenarios: [passing]\nseed: 3\npairs: 120\neval_pairs: 30\neval_every_episodes: 2\n"
          "record_every_steps: 4\npedestrian_perspectives: 0\nthreads: 2\n");
    const CommandRun collect = socnav("collect --config " + path("collect.yaml") + " --out " + path("data.h5"));
    ASSERT_EQ(collect.exit_code, 0) << collect.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static void write(const std::string& name, const std::string& text) {
    socnav::write_file_atomically(path(name), text);
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  /// A BC config of `epochs` epochs (last.pt after each, no numbered snapshots).
  static std::string bc_config(int epochs) {
    const std::string name = "bc_" + std::to_string(epochs) + ".yaml";
    write(name,
          "model: {stem_channels: 4, stream_channels: 4, hidden: 8}\n"
          "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, decay_factor: 0.5}\n"
          "loss: {action_weight: 1.0, social_force_weight: 1.0}\nepochs: " +
              std::to_string(epochs) +
              "\nbatch_size: 16\nseed: 1\nthreads: 2\ncheckpoint_every_epochs: 1000\nshuffle_buffer: 1000\n");
    return path(name);
  }
  /// A GAIL config of `iterations` iterations, evaluated and checkpointed after each.
  static std::string gail_config(int iterations) {
    const std::string name = "gail_" + std::to_string(iterations) + ".yaml";
    write(name, "iterations: " + std::to_string(iterations) +
                    "\nseed: 1\nthreads: 2\nworld: {scenarios: [passing]}\n"
                    "sampling: {draws: 1, episodes_per_draw: 1}\ncost: {collision: 10, gamma: 0.99, lambda: 0.95}\n"
                    "critic: {channels: 4, hidden: 16, batch_size: 32, steps: 1, warmup_iterations: 0}\n"
                    "value: {channels: 4, hidden: 16, epochs: 1}\nevaluation: {every: 1, episodes_per_scenario: 1}\n"
                    "checkpoint_every: 1\n");
    return path(name);
  }
  static fs::path dir_;
};

fs::path FullDiskResume::dir_;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

/// metrics.csv without its timing columns (`seconds` and every `*_s`), which no two runs share.
std::string without_timings(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, kept;
  std::vector<bool> timing;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (timing.empty()) {
      for (const std::string& name : cells) {
        timing.push_back(name == "seconds" || (name.size() > 2 && name.compare(name.size() - 2, 2, "_s") == 0));
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i >= timing.size() || !timing[i]) kept += cells[i] + ",";
    }
    kept += "\n";
  }
  return kept;
}

/// Runs `command` (train-bc or train-gail, its other flags in `args`) to `stages.back()`
/// epochs or iterations: the first stage with room, the next one resumed under a file size
/// limit below last.pt's size, then resumed again with room. Checks each step's outcome
/// and returns the run folder.
std::string run_through_a_full_disk(const std::string& command, const std::vector<std::string>& args,
                                    const std::string& first_config, const std::string& whole_config,
                                    const std::string& out) {
  std::string flags;
  for (const std::string& a : args) flags += " " + a;
  const CommandRun first = socnav(command + " --config " + first_config + flags + " --out " + out);
  EXPECT_EQ(first.exit_code, 0) << first.output;
  const std::string last = out + "/last.pt";
  const std::string before = socnav::read_file(last);

  std::vector<std::string> limited{command, "--config", whole_config};
  limited.insert(limited.end(), args.begin(), args.end());
  for (const std::string& a : {std::string("--out"), out, std::string("--resume")}) limited.push_back(a);
  const CommandRun full = socnav::testing::socnav_under_file_size_limit(limited, before.size() - 1);
  EXPECT_EQ(full.exit_code, 2) << full.output;
  EXPECT_NE(full.output.find("socnav: error: " + last + ": cannot write: File too large\n"), std::string::npos)
      << full.output;
  EXPECT_EQ(socnav::read_file(last), before) << "the last complete checkpoint was lost";
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path() << " was left";
  }

  const CommandRun room = socnav(command + " --config " + whole_config + flags + " --out " + out + " --resume");
  EXPECT_EQ(room.exit_code, 0) << room.output;
  return out;
}

TEST_F(FullDiskResume, TrainBcStoppedAtItsSecondCheckpointResumesToTheUninterruptedRun) {
  const std::vector<std::string> data{"--data", path("data.h5")};
  const CommandRun whole = socnav("train-bc --config " + bc_config(3) + " --data " + path("data.h5") + " --out " +
                                  path("bc_whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::string out = run_through_a_full_disk("train-bc", data, bc_config(1), bc_config(3), path("bc_full"));
  EXPECT_EQ(without_timings(socnav::read_file(out + "/metrics.csv")),
            without_timings(socnav::read_file(path("bc_whole/metrics.csv"))));
}

TEST_F(FullDiskResume, TrainGailStoppedAtItsSecondCheckpointResumesToTheUninterruptedRun) {
  const CommandRun bc = socnav("train-bc --config " + bc_config(1) + " --data " + path("data.h5") + " --out " +
                               path("gail_bc"));
  ASSERT_EQ(bc.exit_code, 0) << bc.output;
  const std::vector<std::string> inputs{"--bc", path("gail_bc/best.pt"), "--data", path("data.h5")};
  const CommandRun whole = socnav("train-gail --config " + gail_config(3) + " --bc " + path("gail_bc/best.pt") +
                                  " --data " + path("data.h5") + " --out " + path("gail_whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::string out =
      run_through_a_full_disk("train-gail", inputs, gail_config(1), gail_config(3), path("gail_full"));
  EXPECT_EQ(without_timings(socnav::read_file(out + "/metrics.csv")),
            without_timings(socnav::read_file(path("gail_whole/metrics.csv"))));
}

/// Runs `command` with `args` into `out` + "_whole", then `cycles` times into `out`,
/// SIGKILLed at a random moment within the whole run's time and resumed (started over
/// when it was killed before its first checkpoint); each result's metrics.csv must be the
/// whole run's, timings aside. Returns how many cycles resumed.
int kill_and_resume(const std::string& command, const std::vector<std::string>& args, const std::string& out,
                    int cycles) {
  std::vector<std::string> whole{command};
  whole.insert(whole.end(), args.begin(), args.end());
  for (const std::string& a : {std::string("--out"), out + "_whole"}) whole.push_back(a);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(socnav::testing::socnav_killed(whole, std::nullopt), 0);
  const long whole_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
  const std::string reference = without_timings(socnav::read_file(out + "_whole/metrics.csv"));
  std::mt19937 rng(5);
  int resumed = 0;
  for (int cycle = 0; cycle < cycles; ++cycle) {
    SCOPED_TRACE(command + " cycle " + std::to_string(cycle));
    fs::remove_all(out);
    std::vector<std::string> killed = whole;
    killed.back() = out;
    socnav::testing::socnav_killed(killed, std::chrono::milliseconds(std::uniform_int_distribution<long>(
                                               whole_ms / 5, std::max(whole_ms, 1L))(rng)));
    std::string flags;
    for (const std::string& a : killed) flags += " " + a;
    const bool resume = fs::exists(out + "/last.pt");
    resumed += resume;
    const CommandRun finished = socnav(flags.substr(1) + (resume ? " --resume" : " --force"));
    EXPECT_EQ(finished.exit_code, 0) << finished.output;
    EXPECT_EQ(without_timings(socnav::read_file(out + "/metrics.csv")), reference);
  }
  return resumed;
}

TEST_F(FullDiskResume, TrainBcAndTrainGailKilledAtRandomMomentsResumeToTheUninterruptedRun) {
  EXPECT_GE(kill_and_resume("train-bc", {"--config", bc_config(6), "--data", path("data.h5")}, path("bc_kill"),
                            socnav::testing::kill_cycles(4)),
            2);
  const CommandRun bc = socnav("train-bc --config " + bc_config(1) + " --data " + path("data.h5") + " --out " +
                               path("kill_bc"));
  ASSERT_EQ(bc.exit_code, 0) << bc.output;
  EXPECT_GE(kill_and_resume("train-gail",
                            {"--config", gail_config(6), "--bc", path("kill_bc/best.pt"), "--data", path("data.h5")},
                            path("gail_kill"), socnav::testing::kill_cycles(4)),
            2);
}

}  // namespace
