// `socnav pipeline` end to end on a tiny preset: every stage runs, a second run skips
// them all, a changed stage config or a removed output reruns that stage and those after
// it only, a stage killed mid-way is never taken for finished output; and the report page
// as headless Chromium renders it.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;
using socnav::testing::CommandRun;
using socnav::testing::socnav;

class PipelineStages : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("socnav_stages_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_presets();
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write_presets() {
    write("collect.yaml",
          "scenarios: [passing]\nseed: 3\npairs: 120\neval_pairs: 30\neval_every_episodes: 2\n"
          "record_every_steps: 4\npedestrian_perspectives: 1\nthreads: 2\n");
    write("bc.yaml",
          "model: {stem_channels: 8, stream_channels: 8, hidden: 32}\n"
          "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, decay_factor: 0.5}\n"
          "loss: {action_weight: 1.0, social_force_weight: 1.0}\n"
          "epochs: 2\nbatch_size: 32\nseed: 1\nthreads: 2\ncheckpoint_every_epochs: 1\nshuffle_buffer: 1000\n");
    write("gail.yaml",
          "iterations: " + std::to_string(gail_iterations_) +
              "\nseed: 1\nthreads: 2\nworld: {scenarios: [passing]}\n"
              "sampling: {draws: 1, episodes_per_draw: 2}\ncost: {collision: 10, gamma: 0.99, lambda: 0.95}\n"
              "critic: {channels: 4, hidden: 16, batch_size: 32, steps: 2, warmup_iterations: 0}\n"
              "value: {channels: 4, hidden: 16, epochs: 1}\nevaluation: {every: 1, episodes_per_scenario: 1}\n"
              "checkpoint_every: 1\n");
    write("tiny.yaml", "collect: " + path("collect.yaml") + "\nbc: " + path("bc.yaml") + "\ngail: " +
                           path("gail.yaml") + "\nevaluate: {seeds: 1, scenarios: [passing], threads: 2}\n");
  }

  void write(const std::string& name, const std::string& text) { socnav::write_file_atomically(path(name), text); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  CommandRun pipeline(const std::string& out) {
    return socnav("pipeline --preset " + path("tiny.yaml") + " --out " + out);
  }

  static bool ran(const CommandRun& r, const std::string& stage) {
    return std::regex_search(r.output, std::regex("pipeline: " + stage + " +runs"));
  }
  static bool skipped(const CommandRun& r, const std::string& stage) {
    return std::regex_search(r.output, std::regex("pipeline: " + stage + " +skipped"));
  }

  /// Starts the pipeline in the background (its output to `log`) and returns its pid once
  /// GAIL has written its first checkpoint, or after 4 minutes.
  int pipeline_until_gail_checkpoint(const std::string& out, const std::string& log) {
    FILE* p = popen(("sh -c '" + std::string(SOCNAV_BINARY) + " pipeline --preset " + path("tiny.yaml") + " --out " +
                     out + " > " + path(log) + " 2>&1 & echo $!'")
                        .c_str(),
                    "r");
    int pid = 0;
    const bool started = fscanf(p, "%d", &pid) == 1;
    pclose(p);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(4);
    while (started && !fs::exists(fs::path(out) / "gail" / "last.pt") && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return pid;
  }

  fs::path dir_;
  int gail_iterations_ = 2;
};

const std::vector<std::string> kStages{"collect", "bc", "gail", "evaluate", "report"};

TEST_F(PipelineStages, RunsEveryStageThenSkipsThemAndRerunsOnlyWhatAChangeReaches) {
  const std::string out = path("run");
  const CommandRun first = pipeline(out);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  for (const std::string& s : kStages) EXPECT_TRUE(ran(first, s)) << s << "\n" << first.output;
  for (const char* f : {"expert.h5", "bc/best.pt", "gail/best.pt", "gail/metrics.csv", "eval/summary.json",
                        "eval/random/summary.json", "report.html", "stages.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  // the report says which robot the evaluation drove (summary.json's platforms)
  EXPECT_NE(socnav::read_file(out + "/report.html").find("<tr><td>platform</td><td>sim_agent</td></tr>"),
            std::string::npos);
  const CommandRun second = pipeline(out);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  for (const std::string& s : kStages) EXPECT_TRUE(skipped(second, s)) << s << "\n" << second.output;

  // demonstrations of GAIL's own (gail_collect): collected in a stage of their own, which
  // GAIL's critic reads; BC and the collection before it stay as they were
  write("demos.yaml", socnav::read_file(path("collect.yaml")) + "expert_noise_std: 0.0\n");
  write("tiny.yaml", socnav::read_file(path("tiny.yaml")) + "gail_collect: " + path("demos.yaml") + "\n");
  const CommandRun demos = pipeline(out);
  ASSERT_EQ(demos.exit_code, 0) << demos.output;
  for (const char* s : {"collect", "bc"}) EXPECT_TRUE(skipped(demos, s)) << s << "\n" << demos.output;
  for (const char* s : {"collect_gail", "gail", "evaluate", "report"})
    EXPECT_TRUE(ran(demos, s)) << s << "\n" << demos.output;
  EXPECT_NE(demos.output.find("expert pairs (" + out + "/expert_gail.h5)"), std::string::npos) << demos.output;

  // a changed BC config: BC and everything after it rerun, collection does not
  write("bc.yaml", socnav::read_file(path("bc.yaml")) + "chunk_size: 16\n");
  const CommandRun third = pipeline(out);
  ASSERT_EQ(third.exit_code, 0) << third.output;
  EXPECT_TRUE(skipped(third, "collect")) << third.output;
  for (const char* s : {"bc", "gail", "evaluate", "report"}) EXPECT_TRUE(ran(third, s)) << s << "\n" << third.output;

  // a changed GAIL config: GAIL, evaluation and report only
  write("gail.yaml", socnav::read_file(path("gail.yaml")) + "# a comment changes the text\n");
  const CommandRun fourth = pipeline(out);
  ASSERT_EQ(fourth.exit_code, 0) << fourth.output;
  EXPECT_TRUE(skipped(fourth, "collect") && skipped(fourth, "bc")) << fourth.output;
  for (const char* s : {"gail", "evaluate", "report"}) EXPECT_TRUE(ran(fourth, s)) << s << "\n" << fourth.output;

  // a removed GAIL folder: GAIL trains again from the same inputs, and what was made from
  // the old policy (evaluation, report) is made again
  fs::remove_all(fs::path(out) / "gail");
  const CommandRun fifth = pipeline(out);
  ASSERT_EQ(fifth.exit_code, 0) << fifth.output;
  EXPECT_TRUE(skipped(fifth, "collect") && skipped(fifth, "bc")) << fifth.output;
  EXPECT_NE(fifth.output.find("pipeline: gail     runs: its output " + out + "/gail/best.pt is missing"),
            std::string::npos)
      << fifth.output;
  for (const char* s : {"evaluate", "report"}) EXPECT_TRUE(ran(fifth, s)) << s << "\n" << fifth.output;

  // every output of a stage counts, not only the checkpoint the next stage reads: a removed
  // metrics.csv is made again (and what followed from that run), and so is an evaluation
  // table cut in the middle of a line
  fs::remove(fs::path(out) / "bc" / "metrics.csv");
  const CommandRun no_metrics = pipeline(out);
  ASSERT_EQ(no_metrics.exit_code, 0) << no_metrics.output;
  EXPECT_TRUE(skipped(no_metrics, "collect")) << no_metrics.output;
  EXPECT_NE(no_metrics.output.find("pipeline: bc       runs: its output " + out + "/bc/metrics.csv is missing"),
            std::string::npos)
      << no_metrics.output;
  for (const char* s : {"gail", "evaluate", "report"})
    EXPECT_TRUE(ran(no_metrics, s)) << s << "\n" << no_metrics.output;
  EXPECT_TRUE(fs::exists(fs::path(out) / "bc" / "metrics.csv"));
  const std::string table = socnav::read_file(out + "/eval/episodes.csv");
  socnav::write_file_atomically(out + "/eval/episodes.csv", table.substr(0, table.rfind(',', table.size() - 2)));
  const CommandRun cut = pipeline(out);
  ASSERT_EQ(cut.exit_code, 0) << cut.output;
  for (const char* s : {"collect", "bc", "gail"}) EXPECT_TRUE(skipped(cut, s)) << s << "\n" << cut.output;
  EXPECT_NE(cut.output.find("pipeline: evaluate runs: its output does not load (" + out + "/eval/episodes.csv: line "),
            std::string::npos)
      << cut.output;
  EXPECT_EQ(socnav::read_file(out + "/eval/episodes.csv"), table);

  // a scenario of the user's own, named by a path relative to the preset: an edit to that
  // file (not the preset) reruns the evaluation and the report, nothing before them
  std::string scenario = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/scenarios/passing.yaml");
  scenario.replace(scenario.find("name: passing"), 13, "name: my_passing");
  write("my_passing.yaml", scenario);
  std::string preset = socnav::read_file(path("tiny.yaml"));
  preset.replace(preset.find("scenarios: [passing]"), 20, "scenarios: [passing, ./my_passing.yaml]");
  write("tiny.yaml", preset);
  ASSERT_EQ(pipeline(out).exit_code, 0);
  scenario.replace(scenario.find("timeout_s: 30"), 13, "timeout_s: 25");
  write("my_passing.yaml", scenario);
  const CommandRun sixth = pipeline(out);
  ASSERT_EQ(sixth.exit_code, 0) << sixth.output;
  for (const char* s : {"collect", "bc", "gail"}) EXPECT_TRUE(skipped(sixth, s)) << s << "\n" << sixth.output;
  for (const char* s : {"evaluate", "report"}) EXPECT_TRUE(ran(sixth, s)) << s << "\n" << sixth.output;
}

// a full disk (a file size limit the process meets as EFBIG) while GAIL writes its first
// checkpoint: one line naming the file and the cause, exit 2, the stages before it kept; run
// again with room, the pipeline finishes with the evaluation an uninterrupted run gives
/// The rows of `policy` in an episodes.csv, less the policy column.
std::vector<std::string> rows_of(const std::string& csv_path, const std::string& policy) {
  std::vector<std::string> rows;
  std::istringstream in(socnav::read_file(csv_path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(policy + ",", 0) == 0) rows.push_back(line.substr(policy.size()));
  }
  return rows;
}

TEST_F(PipelineStages, TrainingSeedsRunTheChainOncePerSeedAndAreEvaluatedTogether) {
  const std::string plain = path("plain"), seeds = path("seeds");
  ASSERT_EQ(pipeline(plain).exit_code, 0);
  const CommandRun run = socnav("pipeline --preset " + path("tiny.yaml") + " --seeds 2 --out " + seeds);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // chain seed 1 is the plain run: the same episodes, bit for bit
  const auto bc_plain = rows_of(plain + "/eval/episodes.csv", "bc"), bc_1 = rows_of(seeds + "/eval/episodes.csv", "bc.1");
  ASSERT_FALSE(bc_plain.empty());
  EXPECT_EQ(bc_1, bc_plain);
  EXPECT_EQ(rows_of(seeds + "/eval/episodes.csv", "gail.1"), rows_of(plain + "/eval/episodes.csv", "gail"));
  // chain seed 2 moves every stage's seed by one, and the configs it keeps say so
  const nlohmann::json log = nlohmann::json::parse(socnav::read_file(seeds + "/seed_2/stages.json"));
  EXPECT_NE(log["stages"]["collect"]["config"].get<std::string>().find("seed: 4  # the chain seed's"), std::string::npos);
  EXPECT_NE(log["stages"]["bc"]["config"].get<std::string>().find("seed: 2  # the chain seed's"), std::string::npos);
  EXPECT_NE(log["stages"]["gail"]["config"].get<std::string>().find("seed: 2  # the chain seed's"), std::string::npos);
  EXPECT_NE(rows_of(seeds + "/eval/episodes.csv", "bc.2"), bc_1) << "another training seed, another policy";
  // one evaluation of both, each stage a method over its training seeds
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(seeds + "/eval/summary.json"));
  // bc, gail's best.pt and its last iterate
  ASSERT_EQ(summary["methods"].size(), 3u);
  EXPECT_EQ(summary["methods"][0]["name"], "bc");
  EXPECT_EQ(summary["methods"][1]["members"], nlohmann::json({"gail.1", "gail.2"}));
  EXPECT_EQ(summary["methods"][2]["members"], nlohmann::json({"gail_last.1", "gail_last.2"}));
  EXPECT_EQ(summary["sources"]["gail_last.2"], seeds + "/seed_2/gail/last.pt");
  const auto& gail = summary["results"]["passing"]["gail"];
  EXPECT_EQ(gail["training_seeds"]["n"], 2);
  EXPECT_EQ(gail["paired"]["unit"], "training seed");
  EXPECT_EQ(gail["paired"]["min_dist_m"]["n"], 2);
  EXPECT_NE(run.output.find("gail         2 seeds"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(seeds + "/report.html"));
  // and a second run skips every stage of every chain
  const CommandRun again = socnav("pipeline --preset " + path("tiny.yaml") + " --seeds 2 --out " + seeds);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(std::regex_search(again.output, std::regex("pipeline: \\w+ +runs"))) << again.output;
}

TEST_F(PipelineStages, AFullDiskStopsThePipelineInOneLineAndARunWithRoomFinishesAsIfUninterrupted) {
  const std::string whole = path("whole"), full = path("full");
  ASSERT_EQ(pipeline(whole).exit_code, 0);
  const std::uintmax_t gail_checkpoint = fs::file_size(whole + "/gail/last.pt");
  // the collection and BC made as the whole run made them (a copied run skips them; the
  // collection's journal, larger than the data set, is then not written again)
  fs::create_directories(full);
  for (const char* made : {"expert.h5", "bc", "stages.json"}) {
    fs::copy(whole + "/" + made, full + "/" + made, fs::copy_options::recursive);
  }
  std::uintmax_t before = 0;  // every file written before that checkpoint
  for (const char* folder : {"bc", "gail"}) {
    for (const auto& f : fs::recursive_directory_iterator(fs::path(whole) / folder)) {
      if (f.is_regular_file() && f.path() != fs::path(whole + "/gail/last.pt"))
        before = std::max(before, f.file_size());
    }
  }
  ASSERT_LT(before, gail_checkpoint) << "no file size limit stops GAIL's checkpoint alone";
  const CommandRun stopped = socnav::testing::socnav_under_file_size_limit(
      {"pipeline", "--preset", path("tiny.yaml"), "--out", full}, (before + gail_checkpoint) / 2);
  EXPECT_EQ(stopped.exit_code, 2) << stopped.output;
  EXPECT_NE(stopped.output.find("socnav: error: " + full + "/gail/last.pt: cannot write: File too large\n"),
            std::string::npos)
      << stopped.output;
  const CommandRun again = pipeline(full);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(skipped(again, "collect") && skipped(again, "bc")) << again.output;
  EXPECT_TRUE(ran(again, "gail")) << again.output;
  EXPECT_EQ(socnav::read_file(full + "/eval/episodes.csv"), socnav::read_file(whole + "/eval/episodes.csv"));
  EXPECT_EQ(socnav::read_file(full + "/eval/random/episodes.csv"),
            socnav::read_file(whole + "/eval/random/episodes.csv"));
}

// A run folder copied elsewhere (new times of change on every file) skips every stage: a
// stage's outputs are judged by their content (the copy reran all of them, 3 min 46 s for
// the quick preset).
TEST_F(PipelineStages, ACopiedRunSkipsEveryStage) {
  const std::string made = path("made"), copied = path("copied");
  ASSERT_EQ(pipeline(made).exit_code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the copies' times differ from the originals'
  fs::copy(made, copied, fs::copy_options::recursive);
  const CommandRun again = pipeline(copied);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  for (const char* stage : {"collect", "bc", "gail", "evaluate", "report"}) {
    EXPECT_TRUE(skipped(again, stage)) << stage << ":\n" << again.output;
  }
  // a file edited in place is still caught
  std::string csv = socnav::read_file(copied + "/bc/metrics.csv");
  csv.back() = csv.back() == '\n' ? ' ' : '\n';
  socnav::write_file_atomically(copied + "/bc/metrics.csv", csv);
  EXPECT_TRUE(ran(pipeline(copied), "bc"));
}

// SIGKILLed at random moments, each rerun finishes with the evaluation of a run that was never
// stopped, whichever stage (collection, BC, GAIL, evaluation, report) the kill hit.
TEST_F(PipelineStages, KilledAtRandomMomentsARerunEvaluatesAsAnUninterruptedRun) {
  const std::string whole = path("whole");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(pipeline(whole).exit_code, 0);
  const long whole_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
  std::mt19937 rng(3);
  for (int cycle = 0; cycle < socnav::testing::kill_cycles(4); ++cycle) {
    SCOPED_TRACE("cycle " + std::to_string(cycle));
    const std::string out = path("killed_" + std::to_string(cycle));
    socnav::testing::socnav_killed(
        {"pipeline", "--preset", path("tiny.yaml"), "--out", out},
        std::chrono::milliseconds(std::uniform_int_distribution<long>(100, std::max(whole_ms, 101L))(rng)));
    const CommandRun again = pipeline(out);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_EQ(socnav::read_file(out + "/eval/episodes.csv"), socnav::read_file(whole + "/eval/episodes.csv"));
    EXPECT_EQ(socnav::read_file(out + "/eval/random/episodes.csv"),
              socnav::read_file(whole + "/eval/random/episodes.csv"));
    fs::remove_all(out);
  }
}

TEST_F(PipelineStages, AStageKilledMidWayIsNeverTakenForFinishedOutput) {
  gail_iterations_ = 10;  // long enough to be caught in the middle
  write_presets();
  const std::string out = path("killed");
  // kill it hard once GAIL has written its first checkpoint
  const int pid = pipeline_until_gail_checkpoint(out, "killed.log");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(fs::exists(fs::path(out) / "gail" / "last.pt")) << socnav::read_file(path("killed.log"));
  kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(fs::exists(fs::path(out) / "report.html"));

  // the next run keeps the finished stages and resumes the killed one from its last checkpoint
  const CommandRun again = pipeline(out);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(skipped(again, "collect") && skipped(again, "bc")) << again.output;
  EXPECT_NE(again.output.find("pipeline: gail     runs: resuming where it was interrupted"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("train-gail: resuming after iteration"), std::string::npos) << again.output;
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
}

TEST_F(PipelineStages, ACtrlCNamesTheCommandThatContinuesThePipeline) {
  gail_iterations_ = 10;
  write_presets();
  const std::string out = path("stopped");
  const int pid = pipeline_until_gail_checkpoint(out, "stopped.log");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(fs::exists(fs::path(out) / "gail" / "last.pt")) << socnav::read_file(path("stopped.log"));
  kill(pid, SIGINT);
  // it stops after the iteration under way: seconds here, a minute under the sanitizers
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (kill(pid, 0) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string log = socnav::read_file(path("stopped.log"));
  EXPECT_NE(log.find("pipeline: stopped in stage gail; `socnav pipeline --preset " + path("tiny.yaml") + " --out " +
                     out + "` continues it"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("add --resume"), std::string::npos) << "pipeline takes no --resume:\n" << log;

  // the stage's time counts the run before the stop as well as the resumed one
  const auto gail_seconds = [&] {
    return nlohmann::json::parse(socnav::read_file(out + "/stages.json"))["stages"]["gail"].value("seconds", 0.0);
  };
  const double before_stop = gail_seconds();
  EXPECT_GT(before_stop, 0.0);
  const CommandRun again = pipeline(out);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("pipeline: gail     runs: resuming where it was interrupted"), std::string::npos)
      << again.output;
  EXPECT_GT(gail_seconds(), before_stop);
}

// SIGTERM as GAIL's last iteration ends (while it draws its curves, after its last check
// for a stop) was swallowed: evaluate and report still ran and the exit code was 0. Then a
// stages.json of the wrong shape is reported, kept aside, and every stage runs again; and a
// stage whose output does not load runs again.
TEST_F(PipelineStages, ASignalAtTheEndOfAStageStopsThePipelineAndAnUnreadableLogRerunsAll) {
  gail_iterations_ = 1;
  write_presets();
  const std::string out = path("term"), log = path("term.log");
  const std::string binary = SOCNAV_BINARY, preset = path("tiny.yaml");
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    execl(binary.c_str(), binary.c_str(), "pipeline", "--preset", preset.c_str(), "--out", out.c_str(), nullptr);
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(4);
  while (!fs::exists(fs::path(out) / "gail" / "last.pt") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string output = socnav::read_file(log);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << output;
  EXPECT_EQ(WEXITSTATUS(status), 130) << output;
  EXPECT_FALSE(fs::exists(fs::path(out) / "report.html")) << output;

  socnav::write_file_atomically(out + "/stages.json", "{\"stages\": [\"collect\"]}\n");
  const CommandRun again = pipeline(out);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find(out + "/stages.json: not a readable pipeline log (stages is not an object); kept as " +
                              out + "/stages.json.unreadable, and every stage runs again"),
            std::string::npos)
      << again.output;
  for (const std::string& s : kStages) EXPECT_TRUE(ran(again, s)) << s << "\n" << again.output;
  EXPECT_TRUE(fs::exists(out + "/stages.json.unreadable"));

  // a finished stage whose output no longer loads (one byte changed in BC's best.pt, or a
  // checkpoint of an earlier socnav) is not taken for done
  std::string best = socnav::read_file(out + "/bc/best.pt");
  best[best.size() / 2] = char(best[best.size() / 2] ^ 1);
  socnav::write_file_atomically(out + "/bc/best.pt", best);
  const CommandRun damaged = pipeline(out);
  ASSERT_EQ(damaged.exit_code, 0) << damaged.output;
  EXPECT_TRUE(skipped(damaged, "collect")) << damaged.output;
  EXPECT_NE(damaged.output.find("pipeline: bc       runs: its output does not load (" + out +
                                "/bc/best.pt: checkpoint is corrupt (checksum"),
            std::string::npos)
      << damaged.output;
  for (const char* s : {"gail", "evaluate", "report"}) EXPECT_TRUE(ran(damaged, s)) << s << "\n" << damaged.output;

  // an output replaced since its stage made it (here the data set, by one of another seed)
  // is not taken for the stage's own: that stage and every one after it run again
  std::string other = socnav::read_file(path("collect.yaml"));
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  write("other_collect.yaml", other);
  ASSERT_EQ(socnav("collect --config " + path("other_collect.yaml") + " --out " + path("other.h5")).exit_code, 0);
  socnav::write_file_atomically(out + "/expert.h5", socnav::read_file(path("other.h5")));
  const CommandRun swapped = pipeline(out);
  ASSERT_EQ(swapped.exit_code, 0) << swapped.output;
  EXPECT_NE(
      swapped.output.find("pipeline: collect  runs: its output changed since it was made (" + out + "/expert.h5)"),
      std::string::npos)
      << swapped.output;
  for (const std::string& s : kStages) EXPECT_TRUE(ran(swapped, s)) << s << "\n" << swapped.output;
}

TEST_F(PipelineStages, TheReportRendersInHeadlessChromiumWithEveryFigureVisible) {
  if (system("command -v chromium > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium is not installed (scripts/bootstrap installs it)";
  }
  const std::string out = path("shown");
  const CommandRun r = pipeline(out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string page = (fs::path(out) / "report.html").string();
  const std::string html = socnav::read_file(page);
  // it loads nothing from the network: its only addresses are links into the viewer
  for (const char* load : {"src=\"http", "src=\"//", "url(http", "https://"}) {
    EXPECT_EQ(html.find(load), std::string::npos) << load;
  }
  const std::string viewer = "href=\"http://127.0.0.1:8470/#scenario=passing&amp;policy=";
  EXPECT_NE(html.find("<td>passing</td><td><a " + viewer + "bc&amp;set=test\">bc</a>"), std::string::npos)
      << "a results row opens its episodes in the viewer";
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(out + "/eval/summary.json"));
  std::size_t panels = 0;
  for (std::size_t at = html.find("<a class=\"panel\" " + viewer); at != std::string::npos;
       at = html.find("<a class=\"panel\" " + viewer, at + 1)) {
    ++panels;
  }
  EXPECT_EQ(panels, summary.at("policies").size()) << "one link per Fig. 8 panel (a policy on passing)";
  EXPECT_NE(html.find("start <code>socnav view " + out + "/eval</code>"), std::string::npos);
  // the DOM after the page's load handler has measured every figure
  const std::string dom_path = path("dom.html");
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --window-size=1280,2000 "
      "--virtual-time-budget=5000 --dump-dom file://" +
      page + " > " + dom_path + " 2> " + path("chromium.log");
  ASSERT_EQ(system(cmd.c_str()), 0) << socnav::read_file(path("chromium.log"));
  const std::string dom = socnav::read_file(dom_path);
  const std::regex figure("figure (\\S+) (\\d+)x(\\d+) natural (\\d+)x(\\d+)");
  int figures = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), figure); it != std::sregex_iterator(); ++it) {
    ++figures;
    for (int k = 2; k <= 5; ++k) EXPECT_GT(std::stoi((*it)[k]), 0) << (*it)[0];
  }
  EXPECT_GE(figures, 5) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("errors 0"), std::string::npos) << "script errors on the page";
  EXPECT_NE(dom.find("<table class=\"results\">"), std::string::npos);
}

}  // namespace
