// Seeded mutants of every kind of file socnav reads, each given to the loader the commands
// use. A loader returns or throws socnav::Error (the commands' exit 2): it never crashes,
// throws anything else (exit 3), takes more than 10 s or a lot of memory. Checksummed kinds
// (checkpoints, policy files) accept no mutant at all.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <functional>

#include "deploy/test_policy.h"
#include "learn/tiny_dataset.h"
#include "socnav/collect/collector.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/json.h"
#include "socnav/core/rng.h"
#include "socnav/core/sectioned_file.h"
#include "socnav/data/dataset.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/gail/gail.h"
#include "socnav/learn/behavior_cloning.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/sensors/camera.h"
#include "socnav/sim/config.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

/// Byte-level changes of a file: a changed, inserted or deleted byte, a cut, a span
/// repeated; for text also a number made extreme and YAML's odd constructs dropped in.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string operator()(const std::string& original, bool text) {
    std::string s = original;
    const int kinds = text ? 8 : 6;
    const int changes = 1 + int(rng_.below(3));
    for (int c = 0; c < changes && !s.empty(); ++c) {
      const std::size_t at = rng_.below(s.size());
      switch (int(rng_.below(std::uint64_t(kinds)))) {
        case 0: s[at] = char(s[at] ^ (1 << rng_.below(8))); break;
        case 1: s[at] = char(rng_.below(256)); break;
        case 2: s.insert(at, 1, char(rng_.below(256))); break;
        case 3: s.erase(at, 1 + rng_.below(16)); break;
        case 4: s.resize(at); break;
        case 5: s.insert(at, s.substr(at, 1 + rng_.below(64))); break;
        case 6: s.insert(at, kNumbers[rng_.below(std::size(kNumbers))]); break;
        default: s.insert(at, kYaml[rng_.below(std::size(kYaml))]); break;
      }
    }
    return s;
  }

 private:
  static constexpr const char* kNumbers[] = {"1e308", "-1", "nan", ".inf", "-0", "99999999999999999999", "0x7f", "1e-320"};
  static constexpr const char* kYaml[] = {"&a ", "*a", "? [a, b]\n: ", "[", "{", "!!binary ", "\n- ", ": ", "\t", "<<: "};
  Rng rng_;
};

/// Runs `load` on `mutants` mutants of `original` written to `path`; returns how many it
/// accepted. A crash ends the test program (ctest reports it); anything but socnav::Error
/// and any mutant slower than 10 s fails the test.
int accepted_mutants(const std::string& original, const std::string& path, bool text, int mutants,
                     std::uint64_t seed, const std::function<void()>& load) {
  Mutator mutate(seed);
  int accepted = 0;
  for (int k = 0; k < mutants; ++k) {
    const std::string bytes = mutate(original, text);
    if (bytes == original) continue;
    write_file_atomically(path, bytes);
    const auto start = std::chrono::steady_clock::now();
    try {
      load();
      ++accepted;
    } catch (const Error&) {
      // a clear refusal: what the commands print as one line with exit 2
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutant " << k << " of " << path << ": not a socnav::Error (exit 3): " << e.what();
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << "mutant " << k << " of " << path;
  }
  return accepted;
}

std::string scratch(const std::string& name) {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("socnav_mutants_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return (dir / name).string();
}

long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

TEST(Mutants, NoChangedCheckpointOrPolicyFileLoads) {
  const std::string bc = deploy::testing::make_checkpoint("mutants_bc");
  const std::string gail = scratch("gail.pt");
  {
    learn::Generator g = learn::load_generator(bc);
    learn::CheckpointMeta meta;
    meta.kind = "gail";
    torch::nn::Linear critic(4, 1);
    learn::save_checkpoint(gail, g, nullptr, meta, [&](torch::serialize::OutputArchive& a) {
      torch::serialize::OutputArchive sub;
      critic->save(sub);
      a.write("gail/critic", sub);
    });
  }
  const std::string policy = scratch("policy.socnav");
  deploy::export_policy(deploy::testing::export_request(bc, policy, "sim_agent"));
  const std::string mutant = scratch("mutant");
  for (const auto& [file, load] : std::vector<std::pair<std::string, std::function<void()>>>{
           {bc, [&] { learn::load_generator(mutant + ".pt"); }},
           {gail, [&] { learn::read_checkpoint_meta(mutant + ".pt"); }},
           {policy, [&] { deploy::DeployedPolicy::load(mutant + ".pt"); }}}) {
    EXPECT_EQ(accepted_mutants(read_file(file), mutant + ".pt", false, 300, 7, load), 0) << file;
  }
  EXPECT_LT(peak_rss_mib(), 4096);
}

TEST(Mutants, APolicyFileWithAValidChecksumAroundAnAliasBombIsRefusedAtOnce) {
  const std::string policy = scratch("bomb.socnav");
  deploy::export_policy(deploy::testing::export_request(deploy::testing::make_checkpoint("mutants_bomb"), policy,
                                                        "sim_agent"));
  const SectionedFileKind kind{"socnav-policy", deploy::kPolicyFormatVersion, {"meta", "weights"}, "policy file", "", ""};
  const std::vector<std::string> sections = read_sectioned_file(read_file(policy), kind, policy);
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k < 9; ++k) {
    const std::string p = "*a" + std::to_string(k - 1);
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [" + p + ", " + p + ", " + p + ", " + p + ", " +
            p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + "]\n";
  }
  write_file_atomically(policy, sectioned_file("socnav-policy", deploy::kPolicyFormatVersion,
                                               {{"meta", bomb + sections[0]}, {"weights", sections[1]}}));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(deploy::DeployedPolicy::load(policy), Error);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(Mutants, DataSetsAreReadOrRefusedClearly) {
  const std::string original = learn::testing::write_tiny_dataset("mutants", 4, 6, 10, 16);
  const std::string mutant = scratch("mutant.h5");
  accepted_mutants(read_file(original), mutant, false, 200, 11, [&] {
    const data::DatasetReader reader(mutant);
    std::vector<data::Sample> all;
    reader.read_range(0, reader.size(), all);
    reader.columns();
  });
  EXPECT_LT(peak_rss_mib(), 4096);
}

TEST(Mutants, EveryKindOfConfigIsReadOrRefusedClearly) {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  const std::string mutant = scratch("mutant.yaml");
  const std::vector<std::pair<std::string, std::function<void()>>> kinds{
      {paths.sim("paper"), [&] { sim::load_sim_config(mutant); }},
      {paths.resolve("sensors", "paper"), [&] { sensors::load_sensor_config(mutant); }},
      {paths.scenario("group_crossing"), [&] { sim::load_scenario(mutant); }},
      {paths.platform("turtlebot3_waffle"), [&] { sim::load_platform(mutant); }},
      {paths.resolve("collect", "dart"), [&] { collect::load_collect_config(mutant); }},
      {paths.resolve("train", "bc_paper"), [&] { learn::load_bc_config(mutant); }},
      {paths.resolve("train", "gail_socnav"), [&] { gail::load_gail_config(mutant); }},
      {paths.resolve("pipeline", "paper"), [&] { ConfigNode::load_file(mutant).child("evaluate"); }},
  };
  std::uint64_t seed = 100;
  for (const auto& [file, load] : kinds) {
    const int accepted = accepted_mutants(read_file(file), mutant, true, 200, seed++, load);
    EXPECT_LT(accepted, 200) << file << ": no mutant refused, so the mutants do not reach the loader";
  }
}

TEST(Mutants, RunLogsAndSummariesAreReadOrRefusedClearly) {
  const std::string log =
      R"({"format": "socnav-pipeline", "version": 1, "gail_stages": ["gail_socnav"], "stages": {"bc": )"
      R"({"fingerprint": "0123", "state": "done", "seconds": 12.5, "made": "4567", "ran": true}}})";
  const std::string mutant = scratch("stages.json");
  accepted_mutants(log, mutant, true, 300, 21, [&] { read_json_file(mutant, "pipeline log"); });
  write_file_atomically(mutant, std::string(1000000, '[') + std::string(1000000, ']'));
  EXPECT_THROW(read_json_file(mutant, "pipeline log"), Error);
}

// what `socnav view` reads of every episode: parsed or refused, never trusted half-way
TEST(Mutants, TrajectoryFilesAreReadOrRefusedClearly) {
  sim::Trajectory t;
  t.scenario = "passing";
  t.seed = 1001;
  t.dt_s = 0.1;
  t.platform = "sim_agent";
  t.walls = {{{-9.0, -2.0}, {9.0, -2.0}}};
  sim::AgentState robot, walker;
  robot.kind = sim::AgentKind::Robot;
  walker.id = 1;
  walker.group = 0;
  for (int k = 0; k < 4; ++k) {
    robot.position = {0.1 * k, 0.0};
    walker.position = {3.0 - 0.1 * k, 0.2};
    t.frames.push_back({robot, walker});
    t.t_s.push_back(0.1 * k);
  }
  t.actions = {{1.0, 0.0}, {0.9, 0.1}, {0.8, 0.2}};
  t.expert_actions = t.actions;
  const std::string mutant = scratch("trajectory.json");
  const int accepted = accepted_mutants(eval::trajectory_to_json(t), mutant, true, 300, 23, [&] {
    const sim::Trajectory back = eval::read_trajectory(mutant);
    // what it accepts is whole: every step has its agents, and actions all but the last
    EXPECT_EQ(back.frames.size(), back.t_s.size());
    for (const auto& frame : back.frames) EXPECT_EQ(frame.size(), back.frames.front().size());
    EXPECT_TRUE(back.actions.empty() || back.actions.size() + 1 == back.frames.size());
  });
  EXPECT_LT(accepted, 300);
}

}  // namespace
}  // namespace socnav
