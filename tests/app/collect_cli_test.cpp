// What `collect`, `render`, `dataset` and `tour` do with the mistakes users make: bad
// flags, outputs that exist or are being written, folders where files belong, Ctrl-C.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <thread>

#include "interrupt.h"
#include "run_socnav.h"
#include "same_pairs.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::failed_as_bad_input;
using socnav::testing::socnav;

class CollectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("socnav_collect_cli_" + test + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // a configs folder of our own, so that a preset name can be tested
    fs::copy(SOCNAV_CONFIGS_DIR, dir_ / "configs", fs::copy_options::recursive);
    // beside it, the recordings that the real-crowd scenarios name as ../../data/eth_ucy
    fs::create_directory_symlink(fs::path(SOCNAV_CONFIGS_DIR).parent_path() / "data", dir_ / "data");
    write_preset("tiny", "[passing]", 40, 4, 2);
  }
  /// configs/collect/NAME.yaml of our configs folder: `pairs` pairs of `scenarios`, every
  /// `record_every`th step, on `threads` threads.
  void write_preset(const std::string& name, const std::string& scenarios, int pairs, int record_every,
                    int threads) const {
    socnav::write_file_atomically(
        (dir_ / ("configs/collect/" + name + ".yaml")).string(),
        "scenarios: " + scenarios + "\nseed: 3\npairs: " + std::to_string(pairs) +
            "\neval_pairs: 10\neval_every_episodes: 2\nrecord_every_steps: " + std::to_string(record_every) +
            "\npedestrian_perspectives: 1\nthreads: " + std::to_string(threads) + "\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  CommandRun run(const std::string& args) const { return socnav("--configs " + path("configs") + " " + args); }

  fs::path dir_;
};

TEST_F(CollectCli, AcceptsAPresetNameAndRefusesToReplaceWithoutForce) {
  const std::string out = path("data.h5");
  const CommandRun first = run("collect --config tiny --out " + out);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(failed_as_bad_input(run("collect --config tiny --out " + out),
                                  "already exists (a data set of 40 pairs): add --force to replace it"));
  const CommandRun forced = run("collect --config tiny --out " + out + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
}

TEST_F(CollectCli, ThreadCountsAreRangeChecked) {
  for (const char* threads : {"0", "-1", "100000"}) {
    EXPECT_TRUE(
        failed_as_bad_input(run("collect --config tiny --out " + path("x.h5") + " --threads " + threads), "--threads"));
  }
  EXPECT_FALSE(fs::exists(path("x.h5.partial")));
}

TEST_F(CollectCli, AFolderWhereAFileBelongsIsRefusedBeforeAnyWork) {
  fs::create_directories(path("data"));
  EXPECT_TRUE(failed_as_bad_input(run("collect --config tiny --out " + path("data")), "is a folder; give a file name"));
  EXPECT_FALSE(fs::exists(path("data.partial")));
  EXPECT_TRUE(failed_as_bad_input(run("collect --config " + path("configs") + " --out " + path("y.h5")),
                                  "is a folder, not a file"));
}

TEST_F(CollectCli, ASecondWriterIsToldAnotherProcessIsWritingIt) {
  const std::string out = path("busy.h5");
  const socnav::OutputLock held(out, socnav::OutputLock::Target::File);
  // what an interrupted run would leave, and what the running writer has open
  std::ofstream(out + ".partial") << "being written";
  EXPECT_TRUE(failed_as_bad_input(run("collect --config tiny --out " + out),
                                  "is being written by another process (pid " + std::to_string(getpid()) + ")"));
}

TEST_F(CollectCli, APartialFromAnInterruptedRunNeedsResumeOrForce) {
  const std::string out = path("left.h5");
  std::ofstream(out + ".partial") << "left behind";
  EXPECT_TRUE(failed_as_bad_input(run("collect --config tiny --out " + out),
                                  "is left from an interrupted run: add --resume to continue it, or --force"));
  EXPECT_TRUE(
      failed_as_bad_input(run("collect --config tiny --out " + path("none.h5") + " --resume"), "nothing to resume"));
}

/// Starts socnav with `args`, sends a SIGINT once it has printed `ready`, and returns its
/// exit code and output.
CommandRun interrupt(const std::string& args, const std::string& ready) {
  const std::string log = (fs::temp_directory_path() / ("socnav_sigint_" + std::to_string(getpid()))).string();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command = "exec " + std::string(SOCNAV_BINARY) + " " + args + " > " + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto printed = [&] {
    std::ifstream in(log);  // the child may not have created it yet
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  while (printed().find(ready) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string output = printed();
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

// a file size limit (a full disk as EFBIG) in the middle of a collection: collect crashed
// (HDF5 closing a file whose write had failed) and printed HDF5's close errors; now one line
// naming the file and the cause, exit 2. The journal, written first, takes the failure and
// keeps a torn record; --resume on a disk with room cuts it off and finishes, with the same
// pairs as a collection that never failed
TEST_F(CollectCli, AWriteBeyondTheFileSizeLimitIsOneLineAndResumesToTheSameData) {
  write_preset("big", "[passing]", 2000, 4, 1);
  const std::string out = path("big.h5"), whole = path("whole.h5");
  const std::string collect = "collect --config big --out ";
  const CommandRun r = socnav::testing::socnav_under_file_size_limit(
      {"--configs", path("configs"), "collect", "--config", "big", "--out", out}, 600 * 1024);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("socnav: error: " + out + ".journal: cannot write the collection journal: File too large\n"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("H5"), std::string::npos) << "HDF5's own messages:\n" << r.output;
  const CommandRun partial = run("dataset info " + out + ".partial");
  EXPECT_NE(partial.output.find("INCOMPLETE"), std::string::npos) << partial.output;

  const CommandRun resumed = run(collect + out + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  // the pairs committed before the failure are kept, not collected again
  std::int64_t kept = 0;
  const std::size_t at = resumed.output.find("collect: 2000 pairs (");
  ASSERT_NE(at, std::string::npos) << resumed.output;
  ASSERT_EQ(std::sscanf(resumed.output.c_str() + at, "collect: 2000 pairs (%ld of them found", &kept), 1);
  EXPECT_GT(kept, 0) << resumed.output;
  ASSERT_EQ(run(collect + whole).exit_code, 0);
  socnav::testing::expect_same_pairs(whole, out);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path() << " was left";
    EXPECT_EQ(entry.path().string().find(".journal"), std::string::npos) << entry.path() << " was left";
  }
}

// The campaign's defect: 4 of 13 resumes after a SIGKILL got other depth images, and 2 of 19
// crashed in glibc. Killed at random moments and at chosen writes (the fault-injection
// hook), every collection resumed to the pairs of one that never stopped.
TEST_F(CollectCli, KilledAtRandomMomentsOrAfterAnyWriteEveryResumeEqualsTheUninterruptedData) {
  write_preset("kill", "[passing, group_crossing]", 600, 1, 2);
  const std::string whole = path("whole.h5"), out = path("killed.h5");
  const std::string collect = "--configs " + path("configs") + " collect --config kill --out " + out;
  const std::vector<std::string> args{"--configs", path("configs"), "collect", "--config", "kill", "--out", out};
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run("collect --config kill --out " + whole).exit_code, 0);
  const auto whole_ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
  std::mt19937 rng(11);
  int resumed = 0;
  for (int cycle = 0; cycle < socnav::testing::kill_cycles(12); ++cycle) {
    SCOPED_TRACE("cycle " + std::to_string(cycle));
    for (const char* suffix : {"", ".partial", ".journal"}) fs::remove(out + suffix);
    // even cycles: a SIGKILL within the uninterrupted run's time; odd: after write 2 to 60
    const bool by_signal = cycle % 2 == 0;
    const int status =
        by_signal ? socnav::testing::socnav_killed(args, std::chrono::milliseconds(std::uniform_int_distribution<long>(
                                                             50, std::max<long>(100, whole_ms.count()))(rng)))
                  : socnav::testing::socnav_killed(args, std::nullopt, std::uniform_int_distribution<int>(2, 60)(rng));
    if (by_signal) {
      EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0));
    } else {
      EXPECT_TRUE(WIFEXITED(status) && (WEXITSTATUS(status) == 137 || WEXITSTATUS(status) == 0)) << status;
    }
    if (!fs::exists(out)) {
      const bool resume = fs::exists(out + ".partial");
      resumed += resume;
      const CommandRun finished = socnav(collect + (resume ? " --resume" : " --force"));
      ASSERT_EQ(finished.exit_code, 0) << finished.output;
    }
    socnav::testing::expect_same_pairs(whole, out);
    EXPECT_FALSE(fs::exists(out + ".journal"));
  }
  EXPECT_GE(resumed, 6);
}

TEST_F(CollectCli, CtrlCStopsResumablyWithExitCode130) {
  // a collection long enough to be caught in the middle
  write_preset("long", "[passing, crossing]", 200000, 1, 2);
  const std::string out = path("long.h5");
  const std::string args = "--configs " + path("configs") + " collect --config long --out " + out;
  const CommandRun once = interrupt(args, "pairs/s");
  EXPECT_EQ(once.exit_code, 130) << once.output;
  EXPECT_NE(once.output.find("stopping after the episode being written (Ctrl-C again to quit at once)"),
            std::string::npos)
      << once.output;
  EXPECT_NE(once.output.find("--resume` continues it"), std::string::npos) << once.output;
  EXPECT_TRUE(fs::exists(out + ".partial"));
  const CommandRun info = socnav("dataset info " + out + ".partial");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("INCOMPLETE"), std::string::npos) << info.output;
}

TEST(InterruptGuard, ASecondSignalQuitsAtOnceWithExitCode130) {
  // in a child, which the second signal ends: the first only asks for a stop
  const pid_t pid = fork();
  if (pid == 0) {
    const socnav::app::InterruptGuard guard("test: stopping soon");
    raise(SIGINT);
    if (!guard.requested()) _exit(1);
    raise(SIGINT);
    _exit(0);  // not reached: the second signal quits
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
}

TEST_F(CollectCli, RenderRejectsSizesStepsSeedsAndPrefixesItCannotHonour) {
  const std::string prefix = path("frame");
  const std::string base = "render --scenario passing --seed 1001 ";
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step 0 --width 0 --out " + prefix), "--width"));
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step 0 --height -5 --out " + prefix), "--height"));
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step -1 --out " + prefix), "--step"));
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step 1000 --out " + prefix), "this episode ends at step"));
  EXPECT_TRUE(failed_as_bad_input(run("render --scenario passing --seed -1 --step 0 --out " + prefix),
                                  "--seed -1 is outside the allowed range"));
  fs::create_directories(path("frames"));
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step 0 --out " + path("frames") + "/"), "is a prefix for file names"));
  EXPECT_FALSE(fs::exists(path("frames/_depth.png")));
  ASSERT_EQ(run(base + "--step 20 --out " + prefix).exit_code, 0);
  EXPECT_TRUE(failed_as_bad_input(run(base + "--step 20 --out " + prefix), "add --force"));
  EXPECT_EQ(run(base + "--step 20 --force --out " + prefix).exit_code, 0);
}

TEST_F(CollectCli, TourRefusesAnEarlierToursOutputsUnlessForcedOrResumed) {
  const std::string out = path("tour");
  ASSERT_EQ(run("tour --expert-only --out " + out).exit_code, 0);
  EXPECT_TRUE(failed_as_bad_input(run("tour --expert-only --out " + out),
                                  "already holds a tour's outputs (trajectories, expert_trajectories.png)"));
  EXPECT_EQ(run("tour --expert-only --force --out " + out).exit_code, 0);
  EXPECT_EQ(run("tour --expert-only --resume --out " + out).exit_code, 0);
}

TEST_F(CollectCli, DemoRunsEveryStageEndToEndOnTinyPresets) {
  socnav::write_file_atomically(path("configs/train/tiny.yaml"),
                                "model: {stem_channels: 4, stream_channels: 4, hidden: 16}\n"
                                "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, "
                                "decay_factor: 0.5}\nloss: {action_weight: 1.0, social_force_weight: 1.0}\n"
                                "epochs: 1\nbatch_size: 16\nseed: 1\nthreads: 2\ncheckpoint_every_epochs: 1\n"
                                "shuffle_buffer: 1000\n");
  const std::string out = path("tour");
  const CommandRun r = run("tour --collect tiny --train tiny --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"expert_trajectories.png", "expert.h5", "bc/best.pt", "eval/summary.json", "eval/episodes.csv",
                        "eval/fig7_min_dist.png", "eval/fig8_trajectories.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  // the evaluation's table: the learned policy first, then the expert and the floor
  EXPECT_NE(r.output.find("ratios to 'bc'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("straight"), std::string::npos) << r.output;
}

}  // namespace
