// `socnav evaluate` as a user meets it: the files it writes, the same bytes for any
// thread count, and one-line errors for policies and scenarios it cannot use.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::failed_as_bad_input;
using socnav::testing::socnav;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_evaluate_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(EvaluateCli, WritesTheReportAndIsByteIdenticalForOneAndTwoThreads) {
  const fs::path dir = scratch("threads");
  const std::string base =
      "evaluate --policy untrained --policy expert --policy straight --scenario passing "
      "--scenario overtaking --seeds 2 --out ";
  const CommandRun one = socnav(base + (dir / "one").string() + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const CommandRun two = socnav(base + (dir / "two").string() + " --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(socnav::read_file((dir / "one/episodes.csv").string()),
            socnav::read_file((dir / "two/episodes.csv").string()));
  EXPECT_EQ(socnav::read_file((dir / "one/random/episodes.csv").string()),
            socnav::read_file((dir / "two/random/episodes.csv").string()));
  // 3 policies x 2 scenarios x 10 test seeds, one header line
  const std::string csv = socnav::read_file((dir / "one/episodes.csv").string());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);
  for (const char* f :
       {"summary.json", "fig7_min_dist.png", "fig7_min_dist.svg", "fig7_travel_time.png", "fig8_trajectories.png",
        "fig8_trajectories.svg", "trajectories/expert/passing_1001.json", "random/summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / "one" / f)) << f;
  }
  // the table names every policy, the expert reaches the goal in every passing episode
  EXPECT_NE(one.output.find("passing     expert     10     1.00"), std::string::npos) << one.output;
  EXPECT_TRUE(failed_as_bad_input(socnav(base + (dir / "one").string()), "add --force"));
}

TEST(EvaluateCli, PoliciesAndScenariosItCannotUseAreOneLineErrors) {
  const fs::path dir = scratch("bad");
  const std::string out = " --out " + (dir / "e").string();
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy expret" + out), "neither a policy name"));
  const std::string truncated = (dir / "best.pt").string();
  std::ofstream(truncated) << "PK not a checkpoint";
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy " + truncated + out), truncated));
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy expert --scenario passng" + out), "passng"));
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy expert --threads 0" + out), "--threads", 2));
  std::string scenario = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/scenarios/passing.yaml");
  scenario.replace(scenario.find("timeout_s"), 9, "timeout_ss");
  socnav::write_file_atomically((dir / "typo.yaml").string(), scenario);
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy expert --scenario " + (dir / "typo.yaml").string() + out),
                                  "timeout_ss is not a known key here (did you mean timeout_s?)"));
}

}  // namespace
