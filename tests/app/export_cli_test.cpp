// `socnav export` as a user meets it: the platform recorded (the one given for a
// checkpoint that records none; platform_cli_test has one that does), an existing file
// kept unless --force, bad flags refused in one line before anything is written.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "../deploy/test_policy.h"
#include "run_socnav.h"
#include "socnav/deploy/policy_file.h"

namespace {

namespace fs = std::filesystem;
using socnav::testing::failed_as_bad_input;
using socnav::testing::socnav;

TEST(ExportCli, RecordsThePlatformAndKeepsAnExistingFileUnlessForced) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_export_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string ckpt = socnav::deploy::testing::make_checkpoint("export_cli");
  const std::string out = (dir / "policy.socnav").string();

  // an older socnav's checkpoint does not say which robot it learned for: no guess
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + ckpt + " --out " + out),
                                  "does not record the platform it was trained for (an older socnav made it): name "
                                  "it with --platform"));
  EXPECT_FALSE(fs::exists(out));
  const auto r = socnav("export --policy " + ckpt + " --out " + out + " --platform sim_agent");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const socnav::deploy::PolicyInfo sim_agent = socnav::deploy::DeployedPolicy::load(out).info();
  EXPECT_EQ(sim_agent.platform.name, "sim_agent");
  EXPECT_EQ(sim_agent.software.rfind(std::string("socnav ") + SOCNAV_EXPECTED_VERSION + " (git ", 0), 0u);
  EXPECT_EQ(sim_agent.preprocessing.crop.width_px, 400);

  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + ckpt + " --out " + out + " --platform turtlebot3_waffle"),
                                  out + " already exists"));
  const auto forced =
      socnav("export --policy " + ckpt + " --out " + out + " --platform turtlebot3_waffle --crop 480x300 --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  const socnav::deploy::PolicyInfo waffle = socnav::deploy::DeployedPolicy::load(out, {0.104}).info();
  EXPECT_EQ(waffle.platform.name, "turtlebot3_waffle");
  EXPECT_DOUBLE_EQ(waffle.platform.camera.height_m, 0.104);
  EXPECT_EQ(waffle.preprocessing.crop.width_px, 480);
  EXPECT_EQ(waffle.preprocessing.crop.height_px, 300);

  const std::string other = (dir / "other.socnav").string();
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + ckpt + " --out " + other + " --platform sim_agent --crop 400"),
                                  "--crop 400 is not WIDTHxHEIGHT in pixels (e.g. 400x250)"));
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + (dir / "none.pt").string() + " --out " + other),
                                  "none.pt: no such file (checkpoint)"));
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + ckpt + " --out " + other + " --platform segway"),
                                  "segway"));
  EXPECT_FALSE(fs::exists(other));
  fs::remove_all(dir);
}

}  // namespace
