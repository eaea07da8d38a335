// `socnav train-bc` and `socnav model info` as a user meets them: flags checked up front,
// presets by name, a locked run folder, Ctrl-C, and a data set with nothing held out.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "../learn/tiny_dataset.h"
#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::socnav;
using socnav::testing::start_socnav;

class TrainCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("socnav_train_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    data_ = socnav::learn::testing::write_tiny_dataset("train_cli_" + std::to_string(getpid()), 8, 8);
    no_eval_ = socnav::learn::testing::write_tiny_dataset("train_cli_noeval_" + std::to_string(getpid()), 3, 8);
  }
  /// A tiny training config of `epochs` epochs.
  static std::string config(int epochs) {
    const std::string path = (dir_ / ("train_" + std::to_string(epochs) + ".yaml")).string();
    socnav::write_file_atomically(path,
                                  "model: {stem_channels: 4, stream_channels: 4, hidden: 8}\n"
                                  "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, "
                                  "decay_factor: 0.5}\nloss: {action_weight: 1.0, social_force_weight: 1.0}\n"
                                  "epochs: " +
                                      std::to_string(epochs) +
                                      "\nbatch_size: 4\nseed: 1\nthreads: 1\ncheckpoint_every_epochs: 1000\n"
                                      "shuffle_buffer: 1000\n");
    return path;
  }
  static std::string out(const std::string& name) {
    fs::remove_all(dir_ / name);
    return (dir_ / name).string();
  }
  static fs::path dir_;
  static std::string data_, no_eval_;
};

fs::path TrainCli::dir_;
std::string TrainCli::data_, TrainCli::no_eval_;

void expect_one_line_error(const CommandRun& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

TEST_F(TrainCli, ThreadsOutsideTheRangeAreOneLineErrors) {
  const std::string args = "train-bc --config " + config(1) + " --data " + data_ + " --out " + out("threads");
  expect_one_line_error(socnav(args + " --threads 0"), "--threads 0 is outside the allowed range [1, 256]");
  expect_one_line_error(socnav(args + " --threads 100000"), "--threads 100000 is outside the allowed range [1, 256]");
  expect_one_line_error(socnav("model info --threads 0"), "--threads 0 is outside the allowed range [1, 256]");
  expect_one_line_error(socnav("model info --threads 100000"), "--threads 100000 is outside the allowed range");
}

TEST_F(TrainCli, PresetNamesAndCheckpointInputSize) {
  const CommandRun quick = socnav("model info --config bc_quick");
  ASSERT_EQ(quick.exit_code, 0) << quick.output;
  EXPECT_NE(quick.output.find("parameters          123726"), std::string::npos) << quick.output;
  expect_one_line_error(socnav("model info --config no_such_preset"), "no_such_preset");
  const std::string run = out("checkpoint");
  const CommandRun r = socnav("train-bc --config " + config(1) + " --data " + data_ + " --out " + run + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_one_line_error(socnav("model info --checkpoint " + run + "/best.pt --width 160"),
                        "a checkpoint has its own model and input size");
}

TEST_F(TrainCli, NothingHeldOutIsSaidAndShownAsNotAvailable) {
  const CommandRun r = socnav("train-bc --config " + config(1) + " --data " + no_eval_ + " --out " + out("noeval"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no held-out pairs: held-out losses are n/a and best.pt follows the training loss"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("action 0."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" / n/a"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("0.00000"), std::string::npos) << r.output;
}

/// Waits (at most a minute) until `log` contains `text`.
bool wait_for(const std::string& log, const std::string& text) {
  for (int i = 0; i < 600; ++i) {
    if (fs::exists(log) && socnav::read_file(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// a full disk (here a file size limit, which the process meets as EFBIG) while last.pt is
// written: LibTorch's writer aborted the process, left last.pt.tmp.PID and lost the epoch.
// Now one line names the file and the cause, exit 2, no temporary stays, and the best.pt
// written before it loads
TEST_F(TrainCli, AFailedCheckpointWriteIsOneLineAndLeavesNoTemporary) {
  const std::string unlimited = out("unlimited");
  ASSERT_EQ(socnav("train-bc --config " + config(1) + " --data " + data_ + " --out " + unlimited).exit_code, 0);
  const auto best = fs::file_size(unlimited + "/best.pt"), last = fs::file_size(unlimited + "/last.pt");
  ASSERT_LT(best, last);
  const std::string limited = out("limited");
  const CommandRun r = socnav::testing::socnav_under_file_size_limit(
      {"train-bc", "--config", config(1), "--data", data_, "--out", limited}, (best + last) / 2);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("socnav: error: " + limited + "/last.pt: cannot write: File too large\n"), std::string::npos)
      << r.output;
  for (const auto& entry : fs::directory_iterator(limited)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }
  const CommandRun best_pt = socnav("model info --checkpoint " + limited + "/best.pt");
  EXPECT_EQ(best_pt.exit_code, 0) << best_pt.output;
}

// A long run: a second writer is turned away at once; Ctrl-C stops it after a batch with
// exit code 130 and a last.pt to resume from.
TEST_F(TrainCli, SecondWriterIsRefusedAndCtrlCStopsCleanly) {
  const std::string run = out("interrupt"), log = (dir_ / "interrupt.log").string();
  const pid_t pid = start_socnav({"train-bc", "--config", config(100000), "--data", data_, "--out", run}, log);
  ASSERT_TRUE(wait_for(log, "held-out pairs")) << socnav::read_file(log);
  const CommandRun second = socnav("train-bc --config " + config(1) + " --data " + data_ + " --out " + run);
  expect_one_line_error(second, "being written by another process");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // inside an epoch
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string output = socnav::read_file(log);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 130) << output;
  EXPECT_NE(output.find("train-bc: stopping after the current batch (Ctrl-C again to quit at once)"), std::string::npos)
      << output;
  EXPECT_NE(output.find("add --resume to continue"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(run + "/last.pt"));
}

}  // namespace
