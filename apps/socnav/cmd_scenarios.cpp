#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>

#include "commands.h"
#include "episode_ending.h"
#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/config.h"
#include "socnav/sim/episode.h"

namespace socnav::app {
namespace {

// randomized starts checked beyond the test seeds: seeds Rng::derive(kRandomBase, k)
constexpr std::uint64_t kRandomBase = 12345;
constexpr int kRandomStarts = 1000;

void list_scenarios(const sim::ConfigPaths& paths) {
  for (const std::string& name : paths.scenario_names()) {
    const sim::ScenarioSpec spec = sim::load_scenario(paths.scenario(name));
    std::cout << std::left << std::setw(24) << name << spec.description << "\n";
  }
}

/// Every start the scenario can draw for these seeds must be a real episode; the error
/// names the file, since the start check itself knows only the scenario's name.
void require_valid_starts(sim::World& world, const std::vector<std::uint64_t>& seeds, const std::string& path) {
  for (const std::uint64_t seed : seeds) {
    world.reset(seed);
    try {
      sim::require_valid_start(world, seed);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
}

Vec2 centre(const sim::PoseSampler& p) { return {0.5 * (p.x.lo + p.x.hi), 0.5 * (p.y.lo + p.y.hi)}; }
Vec2 centre(const sim::PointSampler& p) { return {0.5 * (p.x.lo + p.x.hi), 0.5 * (p.y.lo + p.y.hi)}; }

/// A walker whose straight way to its goal runs through a wall most likely starts on the
/// wall's other side, outside the corridor, and never meets the robot: legal, but rarely meant.
void warn_about_walkers_behind_walls(const sim::ScenarioSpec& spec, const std::string& path) {
  const auto check = [&](const std::string& who, const Vec2& start, const Vec2& goal) {
    for (std::size_t w = 0; w < spec.walls.size(); ++w) {
      if (!segments_cross(spec.walls[w], {start, goal})) continue;
      const Segment& s = spec.walls[w];
      spdlog::warn(
          "{}: {} starts behind a wall: the way from its start ({:g}, {:g}) to its goal ({:g}, {:g}) "
          "crosses layout.walls[{}] [{:g}, {:g}, {:g}, {:g}]",
          path, who, start.x(), start.y(), goal.x(), goal.y(), w, s.a.x(), s.a.y(), s.b.x(), s.b.y());
      return;
    }
  };
  for (std::size_t i = 0; i < spec.pedestrians.size(); ++i) {
    check(fmt::format("pedestrians[{}]", i), centre(spec.pedestrians[i].start), centre(spec.pedestrians[i].goal));
  }
  for (std::size_t i = 0; i < spec.groups.size(); ++i) {
    check(fmt::format("groups[{}]", i), centre(spec.groups[i].start), centre(spec.groups[i].goal));
  }
}

/// Tables, figures and trajectory files are keyed by scenario name: a file of your own
/// named like a built-in scenario would be mixed with it.
void require_own_name(const sim::ScenarioSpec& spec, const std::string& path, const sim::ConfigPaths& paths) {
  const std::vector<std::string> built_in = paths.scenario_names();
  if (std::find(built_in.begin(), built_in.end(), spec.name) == built_in.end()) return;
  const std::string theirs = paths.scenario(spec.name);
  if (std::filesystem::equivalent(path, theirs)) return;
  throw Error(path + ": name '" + spec.name + "' is the built-in scenario " + theirs +
              "'s; give yours a name of its own (tables and trajectory files are keyed by it)");
}

/// Loads the scenario with full validation, checks its starts and runs the expert on the
/// test seeds; prints one summary line, throws on the first problem.
void check_scenario(const sim::ConfigPaths& paths, const std::string& scenario, const std::string& sim_config,
                    const std::string& platform) {
  const std::string path = paths.scenario(scenario);
  sim::World world(sim::load_world_spec(paths, scenario, sim_config, platform));
  const sim::ScenarioSpec& spec = world.spec().scenario;
  require_own_name(spec, path, paths);
  warn_about_walkers_behind_walls(spec, path);
  std::vector<std::uint64_t> random_seeds;
  for (int k = 0; k < kRandomStarts; ++k) random_seeds.push_back(Rng::derive(kRandomBase, std::uint64_t(k)));
  require_valid_starts(world, spec.test_seeds, path);
  require_valid_starts(world, random_seeds, path);

  const expert::SocialForceExpert expert;
  std::map<sim::EpisodeOutcome, int> outcomes;
  std::string failed;
  int failures = 0;
  for (const std::uint64_t seed : spec.test_seeds) {
    sim::Trajectory trajectory;
    const sim::EpisodeOutcome outcome =
        sim::run_episode(
            world, seed, [&](const sim::World& w) { return expert.command(w); }, &trajectory)
            .outcome;
    ++outcomes[outcome];
    // the first three in words, the count of the rest
    if (outcome != sim::EpisodeOutcome::ReachedGoal && ++failures <= 3) {
      failed += fmt::format("{}seed {} ({})", failed.empty() ? "" : "; ", seed, describe_ending(trajectory, outcome));
    }
  }
  if (failures > 3) failed += fmt::format(" and {} more", failures - 3);
  // the expert is the data set's teacher and the evaluation's reference: a scenario it
  // cannot finish teaches failure and measures nothing
  if (!failed.empty()) {
    throw Error(
        fmt::format("{}: the social-force expert does not reach the goal in test {}; move the obstacles, "
                    "starts or goals, or lengthen timeout_s",
                    path, failed));
  }
  std::cout << spec.name << " (" << path << "): valid: " << spec.test_seeds.size() << " test seeds and "
            << kRandomStarts << " random starts; expert on " << world.spec().platform.name << " (timeout " << std::fixed
            << std::setprecision(1) << sim::episode_timeout_s(world.spec())
            << " s) in the test seeds: " << outcomes[sim::EpisodeOutcome::ReachedGoal] << " reached the goal, "
            << outcomes[sim::EpisodeOutcome::Collision] << " collided, " << outcomes[sim::EpisodeOutcome::Timeout]
            << " timed out";
  if (outcomes[sim::EpisodeOutcome::NumericalError] > 0) {
    std::cout << ", " << outcomes[sim::EpisodeOutcome::NumericalError] << " numerical error";
  }
  if (!spec.obstacles.empty()) {
    std::cout << "; the scenario has " << spec.obstacles.size() << " obstacle"
              << (spec.obstacles.size() == 1 ? "" : "s");
  }
  std::cout << std::endl;
}

// bodies are "apart" up to this overlap (the contact's tolerance)
constexpr double kApartM = 0.02;

/// The expert on `episodes` randomized starts: the deepest overlap between bodies the world
/// moves (World::deepest_body_overlap_m) over every step of each.
void report_overlaps(sim::World& world, int episodes) {
  const expert::SocialForceExpert expert;
  double deepest = 0.0;
  int overlapping = 0;
  std::uint64_t deepest_seed = 0;
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t seed = Rng::derive(kRandomBase, std::uint64_t(k));
    double episode_deepest = world.reset(seed).done() ? 0.0 : world.deepest_body_overlap_m();
    while (!world.state().done()) {
      world.step(expert.command(world));
      episode_deepest = std::max(episode_deepest, world.deepest_body_overlap_m());
    }
    overlapping += episode_deepest > kApartM;
    if (episode_deepest > deepest) deepest = episode_deepest, deepest_seed = seed;
  }
  std::cout << fmt::format(
      " bodies over {} random starts with the expert: {} with an overlap over {:g} m; the "
      "deepest {:.3f} m{}\n",
      episodes, overlapping, kApartM, deepest, deepest > 0.0 ? fmt::format(" (seed {})", deepest_seed) : "");
}

}  // namespace

void add_scenarios_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::vector<std::string> check;
    std::string sim_config = "paper", platform;
    int overlaps = 0;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("scenarios", "list the scenarios with a one-line description each, or check scenarios");
  auto* check = cmd->add_option("--check", opts->check,
                                "scenario name or YAML file to validate: its keys, 1000 random starts and the test "
                                "seeds' starts, then the expert on the test seeds (repeatable)");
  cmd->add_option("--sim-config", opts->sim_config, "pedestrian model preset or YAML file for --check")
      ->capture_default_str()
      ->needs(check);
  cmd->add_option("--platform", opts->platform,
                  "robot platform preset or YAML file for --check (default: the "
                  "scenario's)")
      ->needs(check);
  cmd->add_option("--overlaps", opts->overlaps,
                  "also run the expert on this many random starts and report the deepest overlap between bodies, 0 "
                  "to 100000")
      ->check(CLI::Range(0, 100000))
      ->needs(check);
  cmd->callback([opts, &global] {
    const sim::ConfigPaths paths{global.configs_dir};
    if (opts->check.empty()) {
      list_scenarios(paths);
      return;
    }
    for (const std::string& scenario : opts->check) {
      // the overlaps first: they say something of a pedestrian model that fails the check
      if (opts->overlaps > 0) {
        sim::World world(sim::load_world_spec(paths, scenario, opts->sim_config, opts->platform));
        std::cout << scenario << ":";
        report_overlaps(world, opts->overlaps);
      }
      check_scenario(paths, scenario, opts->sim_config, opts->platform);
    }
  });
}

}  // namespace socnav::app
