#include <spdlog/spdlog.h>

#include "commands.h"
#include "episode_ending.h"
#include "socnav/core/error.h"
#include "socnav/core/output.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"

namespace socnav::app {
void add_simulate_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string scenario, out, sim_config = "paper", platform, seed;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("simulate", "run one episode with the social-force expert driving the robot");
  cmd->add_option("--scenario", opts->scenario, "scenario name (see `socnav scenarios`) or YAML file")->required();
  cmd->add_option("--seed", opts->seed, "episode seed, 0 to 18446744073709551615")->required();
  cmd->add_option("--out", opts->out, "trajectory JSON file to write")->required();
  cmd->add_option("--sim-config", opts->sim_config, "pedestrian model preset or YAML file")->capture_default_str();
  cmd->add_option("--platform", opts->platform, "robot platform preset or YAML file (default: the scenario's)");
  cmd->add_flag("--force", opts->force, "replace an existing --out file");
  cmd->callback([opts, &global] {
    // every input and the output are checked before the episode runs
    const std::uint64_t seed = parse_seed(opts->seed);
    sim::World world(sim::load_world_spec({global.configs_dir}, opts->scenario, opts->sim_config, opts->platform));
    check_output_file(opts->out);
    refuse_to_replace(opts->out, "a trajectory file", opts->force);
    const OutputLock lock(opts->out, OutputLock::Target::File);
    const expert::SocialForceExpert expert;
    sim::Trajectory trajectory;
    const sim::EpisodeSummary s = sim::run_episode(
        world, seed, [&](const sim::World& w) { return expert.command(w); }, &trajectory);
    eval::write_trajectory(opts->out, trajectory);
    spdlog::info("{} seed {}: {} after {:.1f} s, {} collisions, min-dist {:.2f} m -> {}", trajectory.scenario, seed,
                 sim::to_string(s.outcome), s.travel_time_s, s.collisions, s.min_dist_m, opts->out);
    if (s.outcome != sim::EpisodeOutcome::ReachedGoal) {
      spdlog::warn("{} seed {}: {}", trajectory.scenario, seed, describe_ending(trajectory, s.outcome));
    }
  });
}

}  // namespace socnav::app
