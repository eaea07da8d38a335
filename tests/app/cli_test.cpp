// The socnav command line as a user meets it: outputs, determinism and error handling.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "front_end.h"
#include "run_socnav.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/text.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::socnav;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, ScenariosListsTheSeventeenWithDescriptions) {
  const CommandRun r = socnav("scenarios");
  EXPECT_EQ(r.exit_code, 0);
  // the paper's six, three with obstacles, four real crowds in two modes each
  EXPECT_EQ(lines(r.output), 17);
  EXPECT_EQ(r.output.rfind("passing ", 0), 0u);
  EXPECT_NE(r.output.find("\nhall_boxes "), std::string::npos) << r.output;
}

TEST(Cli, SimulateIsByteIdenticalForTheSameSeed) {
  const fs::path dir = scratch("determinism");
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 9 --out " + (dir / "a.json").string()).exit_code, 0);
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 9 --out " + (dir / "b.json").string()).exit_code, 0);
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 10 --out " + (dir / "c.json").string()).exit_code, 0);
  const std::string a = socnav::read_file((dir / "a.json").string());
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, socnav::read_file((dir / "b.json").string()));
  EXPECT_NE(a, socnav::read_file((dir / "c.json").string()));
}

void expect_one_line_error(const CommandRun& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

TEST(Cli, UnknownScenarioIsOneLineAndExitTwo) {
  expect_one_line_error(socnav("simulate --scenario nowhere --seed 1 --out /tmp/x.json"), "unknown scenario 'nowhere'");
}

TEST(Cli, MalformedYamlIsOneLineAndExitTwo) {
  const fs::path dir = scratch("malformed");
  socnav::write_file_atomically((dir / "broken.yaml").string(), "name: [unclosed\n");
  expect_one_line_error(
      socnav("simulate --scenario " + (dir / "broken.yaml").string() + " --seed 1 --out " + (dir / "x.json").string()),
      "broken.yaml: malformed YAML at line");
}

// the system's refusals of a path (std::filesystem's exceptions) were exit 3 with
// "internal error" and libstdc++'s text
TEST(Cli, ASymlinkLoopOrANameTooLongIsOneLineAndExitTwo) {
  const fs::path dir = scratch("paths");
  fs::create_symlink(dir / "b", dir / "a");
  fs::create_symlink(dir / "a", dir / "b");
  const std::string loop = (dir / "a" / "x.yaml").string();
  expect_one_line_error(socnav("simulate --scenario " + loop + " --seed 1 --out " + (dir / "x.json").string()),
                        "Too many levels of symbolic links");
  const std::string long_name = (dir / std::string(300, 'n')).string() + ".yaml";
  expect_one_line_error(socnav("simulate --scenario " + long_name + " --seed 1 --out " + (dir / "x.json").string()),
                        "File name too long");
}

TEST(Cli, OutOfRangeParameterIsOneLineAndExitTwo) {
  const fs::path dir = scratch("range");
  std::string text = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sim/paper.yaml");
  text.replace(text.find("fov_deg: 70.0"), 13, "fov_deg: 500");
  socnav::write_file_atomically((dir / "sim.yaml").string(), text);
  expect_one_line_error(socnav("simulate --scenario passing --seed 1 --sim-config " + (dir / "sim.yaml").string() +
                               " --out " + (dir / "x.json").string()),
                        "sim.yaml: social_force.fov_deg = 500 is outside the allowed range [1, 360]");
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

TEST(Cli, MissingFlagIsExitTwo) { EXPECT_EQ(socnav("simulate --scenario passing").exit_code, 2); }

TEST(Cli, RenderWritesDepthVisualisationAndRgbPngs) {
  const fs::path dir = scratch("render");
  const std::string prefix = (dir / "frame").string();
  const CommandRun r = socnav("render --scenario group_crossing --seed 6001 --step 30 --out " + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string depth = socnav::read_file(prefix + "_depth.png");
  // PNG header: IHDR width 80, height 50, bit depth 16, grey
  ASSERT_GT(depth.size(), 26u);
  EXPECT_EQ(std::uint8_t(depth[19]), 80);
  EXPECT_EQ(std::uint8_t(depth[23]), 50);
  EXPECT_EQ(std::uint8_t(depth[24]), 16);
  EXPECT_EQ(std::uint8_t(depth[25]), 0);
  const std::string rgb = socnav::read_file(prefix + "_rgb.png");
  EXPECT_EQ(std::uint8_t(rgb[24]), 8);
  EXPECT_EQ(std::uint8_t(rgb[25]), 2);  // truecolour
  EXPECT_TRUE(fs::exists(prefix + "_depth_vis.png"));
}

TEST(Cli, RenderRejectsBadAgentAndBadCameraConfig) {
  const fs::path dir = scratch("render_bad");
  expect_one_line_error(socnav("render --scenario passing --seed 1 --step 0 --agent 7 --out " + (dir / "x").string()),
                        "--agent 7: this scenario has agents 0 to 1");
  std::string text = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sensors/paper.yaml");
  text.replace(text.find("width_px: 80"), 12, "width_px: 0");
  socnav::write_file_atomically((dir / "cam.yaml").string(), text);
  expect_one_line_error(socnav("render --scenario passing --seed 1 --step 0 --sensor-config " +
                               (dir / "cam.yaml").string() + " --out " + (dir / "x").string()),
                        "cam.yaml: camera.width_px = 0 is outside the allowed range [1, 8192]");
}

TEST(Cli, TourWritesTableTrajectoriesAndFigure) {
  const fs::path dir = scratch("tour");
  const CommandRun r = socnav("tour --expert-only --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name :
       {"passing", "overtaking", "crossing", "group_passing_out", "group_passing_between", "group_crossing",
        "pillar_corridor", "doorway", "hall_boxes", "crowd_eth", "crowd_univ_replay"}) {
    EXPECT_NE(r.output.find(std::string(name) + " "), std::string::npos) << name;
  }
  EXPECT_NE(r.output.find("10/10"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "trajectories"), fs::directory_iterator()), 170);
  EXPECT_TRUE(fs::exists(dir / "expert_trajectories.png"));
}

// socnav-learn run directly, which socnav runs for the learning commands
CommandRun socnav_learn(const std::string& args) {
  FILE* pipe = popen((std::string(SOCNAV_LEARN_BINARY) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  return {WEXITSTATUS(pclose(pipe)), out};
}

// the lines of s, in order
std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// the description that help text gives a command in its list of commands, or "" if none
std::string listed_description(const std::string& help, const std::string& command) {
  const std::regex entry("^  " + command + " +(\\S.*)$");
  std::smatch m;
  for (const std::string& line : split_lines(help)) {
    if (std::regex_match(line, m, entry)) return m[1];
  }
  return "";
}

// written out here, apart from front_end's list, so that a command dropped from it shows
const char* const kAllCommands[] = {"scenarios", "simulate", "tour",       "render",   "collect",
                                    "dataset",   "train-bc", "train-gail", "pipeline", "report",
                                    "model",     "evaluate", "export",     "view",     "crowds"};

TEST(Cli, HelpListsEveryCommandWithTheDescriptionItsProgramGives) {
  const CommandRun r = socnav("--help");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : kAllCommands) EXPECT_NE(listed_description(r.output, name), "") << name << "\n" << r.output;
  // socnav lists the learning commands for socnav-learn, which defines them
  const CommandRun learn = socnav_learn("--help");
  ASSERT_EQ(learn.exit_code, 0) << learn.output;
  for (const socnav::app::CommandSummary& c : socnav::app::learning_commands()) {
    EXPECT_EQ(listed_description(r.output, c.name), listed_description(learn.output, c.name)) << c.name;
    EXPECT_NE(listed_description(learn.output, c.name), "") << c.name;
  }
  // the main job is the pipeline (README): the help says so, not of tour
  EXPECT_NE(listed_description(r.output, "pipeline").find("the main job"), std::string::npos);
  EXPECT_EQ(listed_description(r.output, "tour").find("the main job"), std::string::npos);
}

TEST(Cli, LearningCommandShowsItsOwnHelp) {
  const CommandRun r = socnav("train-bc --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--config", "--data", "--out", "--resume"}) {
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag << "\n" << r.output;
  }
}

TEST(Cli, VersionNamesTheReleaseAndCommitInBothPrograms) {
  const std::regex expected("socnav " + std::regex_replace(SOCNAV_EXPECTED_VERSION, std::regex("\\."), "\\.") +
                            " \\(git ([0-9a-f]{7,40}(-dirty)?|unknown)\\)\n");
  for (const char* args : {"--version", "scenarios --version", "model --version"}) {
    const CommandRun r = socnav(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_TRUE(std::regex_match(r.output, expected)) << args << ": " << r.output;
  }
  EXPECT_EQ(socnav_learn("--version").output, socnav("--version").output);
}

TEST(Cli, VersionNamesTheCommitTheBinaryWasBuiltFromNotTheOneCMakeWasConfiguredAt) {
  const std::string source = std::filesystem::path(SOCNAV_CONFIGS_DIR).parent_path().string();
  FILE* git = popen(("git -C '" + source + "' describe --always --dirty 2>/dev/null").c_str(), "r");
  ASSERT_NE(git, nullptr);
  char line[128] = {0};
  const bool read = std::fgets(line, sizeof line, git) != nullptr;
  pclose(git);
  if (!read) GTEST_SKIP() << "not a git checkout";
  std::string commit = line;
  commit.erase(commit.find_last_not_of(" \n") + 1);
  EXPECT_NE(socnav("--version").output.find("(git " + commit + ")"), std::string::npos)
      << socnav("--version").output << " vs git describe " << commit;
}

void expect_unknown_command(const std::string& args, const std::string& first_line,
                            const std::vector<std::string>& listed) {
  const CommandRun r = socnav(args);
  EXPECT_EQ(r.exit_code, 2) << args;
  const std::vector<std::string> out = split_lines(r.output);
  ASSERT_FALSE(out.empty()) << args;
  EXPECT_EQ(out[0], first_line);
  EXPECT_EQ(lines(r.output), 2 + int(listed.size())) << r.output;  // the error, "commands:", one line each
  for (const std::string& name : listed) EXPECT_NE(listed_description(r.output, name), "") << name << "\n" << r.output;
}

TEST(Cli, MistypedCommandSuggestsTheNearestAndListsTheCommands) {
  const std::vector<std::string> all(std::begin(kAllCommands), std::end(kAllCommands));
  expect_unknown_command("scenarioss", "socnav: error: unknown command 'scenarioss' (did you mean 'scenarios'?)", all);
  expect_unknown_command("--configs " SOCNAV_CONFIGS_DIR " simualte",
                         "socnav: error: unknown command 'simualte' (did you mean 'simulate'?)", all);
  expect_unknown_command("trian-bc", "socnav: error: unknown command 'trian-bc' (did you mean 'train-bc'?)", all);
  expect_unknown_command("train-gal", "socnav: error: unknown command 'train-gal' (did you mean 'train-gail'?)", all);
  expect_unknown_command("pipelin", "socnav: error: unknown command 'pipelin' (did you mean 'pipeline'?)", all);
  // nothing is near enough to suggest
  expect_unknown_command("fly", "socnav: error: unknown command 'fly'", all);
  expect_unknown_command("", "socnav: error: missing command", all);
}

TEST(Cli, TheRenamedDemoCommandNamesTheTourAndTheMainJob) {
  const CommandRun r = socnav("demo --expert-only");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'demo' (the tour is `socnav tour`; `make demo` runs `socnav pipeline "
                          "--preset quick`)"),
            std::string::npos)
      << r.output;
}

TEST(Cli, MistypedSubcommandSuggestsTheNearest) {
  expect_unknown_command("dataset inf", "socnav: error: unknown command 'dataset inf' (did you mean 'dataset info'?)",
                         {"info", "export"});
  expect_unknown_command("model inof", "socnav: error: unknown command 'model inof' (did you mean 'model info'?)",
                         {"info"});
  expect_unknown_command("dataset", "socnav: error: missing command after 'dataset'", {"info", "export"});
}

TEST(Cli, EditDistanceCountsEditsAndNeighbourSwaps) {
  using socnav::edit_distance;
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "info"), 4u);
  EXPECT_EQ(edit_distance("scenarioss", "scenarios"), 1u);
  EXPECT_EQ(edit_distance("simualte", "simulate"), 1u);  // one swap
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  // a swapped pair is not edited again: 3, where unrestricted Damerau-Levenshtein gives 2
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
}

// a copy of the configs with only the passing scenario
fs::path configs_with_one_scenario(const std::string& name) {
  const fs::path dir = scratch(name) / "configs";
  fs::copy(SOCNAV_CONFIGS_DIR, dir, fs::copy_options::recursive);
  for (const auto& entry : fs::directory_iterator(dir / "scenarios")) {
    if (entry.path().filename() != "passing.yaml") fs::remove(entry.path());
  }
  return dir;
}

TEST(Cli, ConfigsIsAcceptedBeforeOrAfterTheCommand) {
  const fs::path configs = configs_with_one_scenario("configs_anywhere");
  for (const std::string& args :
       {"--configs " + configs.string() + " scenarios", "scenarios --configs " + configs.string()}) {
    const CommandRun r = socnav(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_EQ(lines(r.output), 1) << args << "\n" << r.output;
    EXPECT_EQ(r.output.rfind("passing ", 0), 0u) << args << "\n" << r.output;
  }
}

TEST(Cli, ConfigsIsAcceptedAfterALearningCommand) {
  const fs::path configs = configs_with_one_scenario("configs_learn");
  const fs::path out = configs.parent_path() / "tour";
  const CommandRun r = socnav("tour --expert-only --out " + out.string() + " --configs " + configs.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("passing "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("crossing "), std::string::npos) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "trajectories"), fs::directory_iterator()), 10);
}

// what a run prints with the dynamic loader's list of the files it loads
CommandRun socnav_listing_loaded_files(const std::string& args) {
  setenv("LD_DEBUG", "files", 1);
  const CommandRun r = socnav(args);
  unsetenv("LD_DEBUG");
  return r;
}

TEST(Cli, CommandsWithoutLearningDoNotLoadLibTorch) {
  for (const char* args : {"scenarios", "--help", "--version", "dataset --help"}) {
    const CommandRun r = socnav_listing_loaded_files(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find("file=libstdc++"), std::string::npos) << args << ": the loader listed nothing";
    EXPECT_EQ(r.output.find("libtorch"), std::string::npos) << args;
  }
  const CommandRun learn = socnav_listing_loaded_files("train-bc --help");
  EXPECT_EQ(learn.exit_code, 0);
  EXPECT_NE(learn.output.find("file=libtorch_cpu.so"), std::string::npos);
}

// what work printed on stderr and the exit code it got
std::pair<std::string, int> stderr_and_exit_code(const std::function<int()>& work) {
  ::testing::internal::CaptureStderr();
  const int code = socnav::app::exit_code_of(work);
  return {::testing::internal::GetCapturedStderr(), code};
}

TEST(Cli, ExitCodesNameWhatHappened) {
  EXPECT_EQ(stderr_and_exit_code([] { return 0; }), std::make_pair(std::string(), 0));
  EXPECT_EQ(stderr_and_exit_code([]() -> int { throw socnav::Interrupted("collection stopped at 120 pairs"); }),
            std::make_pair(std::string("socnav: interrupted: collection stopped at 120 pairs\n"), 130));
  EXPECT_EQ(stderr_and_exit_code([]() -> int { throw socnav::Error("x.yaml: seed = -1 is outside [0, 2^31)"); }),
            std::make_pair(std::string("socnav: error: x.yaml: seed = -1 is outside [0, 2^31)\n"), 2));
  EXPECT_EQ(stderr_and_exit_code([]() -> int { throw std::logic_error("bad index"); }),
            std::make_pair(std::string("socnav: internal error: bad index\n"), 3));
}

}  // namespace
