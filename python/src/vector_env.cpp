#include "vector_env.h"

#include <algorithm>
#include <cmath>

#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/rollout/policy.h"

namespace socnav::python {
namespace {

void require_non_negative(double value, const char* field) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw Error(std::string("VectorEnv: ") + field + " must be finite and >= 0, got " + std::to_string(value));
}

double distance_to_goal_m(const sim::WorldState& state) {
  const sim::AgentState& robot = state.robot();
  return (robot.goal - robot.position).norm();
}

sensors::SensorConfig load_sensors(const VectorEnvConfig& config) {
  config.validate();
  return sensors::load_sensor_config(sim::ConfigPaths{config.configs_dir}.resolve("sensors", config.sensor_config));
}

void put2(float* row, const Vec2& v) {
  row[0] = float(v.x());
  row[1] = float(v.y());
}

}  // namespace

void RewardConfig::validate() const {
  require_non_negative(progress_per_m, "progress_per_m");
  require_non_negative(goal_bonus, "goal_bonus");
  require_non_negative(collision_penalty, "collision_penalty");
}

void VectorEnvConfig::validate() const {
  if (scenarios.empty()) throw Error("VectorEnv: scenarios is empty (e.g. ['passing'])");
  if (num_envs < 1 || num_envs > 4096)
    throw Error("VectorEnv: num_envs must be in [1, 4096], got " + std::to_string(num_envs));
  reward.validate();
}

VectorEnv::VectorEnv(const VectorEnvConfig& config) : config_(config), observer_(load_sensors(config)) {
  const sim::ConfigPaths paths{config.configs_dir};
  std::vector<sim::WorldSpec> specs;
  for (const std::string& s : config.scenarios) {
    specs.push_back(sim::load_world_spec(paths, s, config.sim_config, config.platform));
    scenario_names_.push_back(specs.back().scenario.name);
    test_seeds_.push_back(specs.back().scenario.test_seeds);
  }
  for (int i = 0; i < config.num_envs; ++i) {
    const std::size_t s = std::size_t(i) % specs.size();
    envs_.push_back(Env{sim::World(specs[s]), s, Rng::derive(config.seed, std::uint64_t(i)), 0, true, {}});
  }
  const sensors::CameraConfig& camera = observer_.config().camera;
  perception_ = {camera.hfov_deg, camera.far_m};
  metrics_ = eval::MetricsConfig::for_sim(specs.front().sim);
  const std::size_t n = envs_.size(), pixels = std::size_t(width_px()) * std::size_t(height_px());
  depth_.assign(n * pixels, 0.0f);
  for (auto* v : {&desired_force_, &expert_action_, &social_force_, &velocity_mps_}) v->assign(2 * n, 0.0f);
  rewards_.assign(n, 0.0);
  goal_distance_m_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  episode_seed_.assign(n, 0);
  scenario_index_.assign(n, 0);
  finished_.assign(n, std::nullopt);
}

void VectorEnv::reset(std::optional<std::uint64_t> seed, const std::vector<std::uint64_t>& episode_seeds) {
  if (closed_) throw Error("VectorEnv.reset: the environment is closed");
  if (!episode_seeds.empty() && episode_seeds.size() != envs_.size())
    throw Error("VectorEnv.reset: " + std::to_string(episode_seeds.size()) + " episode seeds for " +
                std::to_string(envs_.size()) + " environments");
  if (seed) config_.seed = *seed;
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    if (seed) {
      envs_[i].stream = Rng::derive(config_.seed, i);
      envs_[i].episode = 0;
    }
    begin_episode(i, episode_seeds.empty() ? std::nullopt : std::optional<std::uint64_t>(episode_seeds[i]));
    rewards_[i] = 0.0;
    terminated_[i] = truncated_[i] = 0;
    finished_[i].reset();
    write_observation(i);
  }
}

void VectorEnv::step(const double* actions) {
  if (closed_) throw Error("VectorEnv.step: the environment is closed");
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    const double* a = actions + 2 * i;
    if (!std::isfinite(a[0]) || !std::isfinite(a[1]))
      throw Error("VectorEnv.step: actions[" + std::to_string(i) + "] = (" + std::to_string(a[0]) + ", " +
                  std::to_string(a[1]) + ") is not finite");
  }
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    finished_[i].reset();
    if (envs_[i].needs_reset) {
      begin_episode(i);
      rewards_[i] = 0.0;
      terminated_[i] = truncated_[i] = 0;
    } else {
      advance(i, actions + 2 * i);
    }
    write_observation(i);
  }
}

void VectorEnv::begin_episode(std::size_t i, std::optional<std::uint64_t> given_seed) {
  Env& e = envs_[i];
  const std::uint64_t derived = Rng::derive(e.stream, e.episode++);
  const std::uint64_t seed = given_seed.value_or(derived);
  const sim::WorldState& s = e.world.reset(seed);
  sim::require_valid_start(e.world, seed);
  const sim::WorldSpec& spec = e.world.spec();
  e.trajectory = sim::Trajectory{spec.scenario.name, seed,       spec.sim.control_dt_s, spec.platform.name,
                                 spec.scenario.walls, s.obstacles, {s.t_s},             {s.agents},
                                 {},                  {},          {}};
  e.needs_reset = false;
  episode_seed_[i] = seed;
  scenario_index_[i] = std::int64_t(e.scenario);
}

void VectorEnv::advance(std::size_t i, const double* action) {
  Env& e = envs_[i];
  const double before_m = distance_to_goal_m(e.world.state());
  const int contacts_before = e.world.state().collisions;
  const rollout::Action a{float(action[0]), float(action[1])};
  const sim::WorldState& s = e.world.step(rollout::to_command(a, e.world.spec().platform));
  e.trajectory.t_s.push_back(s.t_s);
  e.trajectory.frames.push_back(s.agents);

  // reward: progress toward the goal, the goal's bonus, contacts begun
  const RewardConfig& r = config_.reward;
  const double progress_m = before_m - distance_to_goal_m(s);
  double reward = std::isfinite(progress_m) ? r.progress_per_m * progress_m : 0.0;
  if (s.outcome == sim::EpisodeOutcome::ReachedGoal) reward += r.goal_bonus;
  reward -= r.collision_penalty * double(s.collisions - contacts_before);
  rewards_[i] = reward;

  truncated_[i] = s.outcome == sim::EpisodeOutcome::Timeout;
  terminated_[i] = s.done() && !truncated_[i];
  if (s.done()) {
    e.trajectory.summary = sim::summarise(s);
    finished_[i] = eval::compute_metrics(e.trajectory, metrics_, "python");
    e.needs_reset = true;
  }
}

void VectorEnv::write_observation(std::size_t i) {
  const sim::World& world = envs_[i].world;
  observer_.update(world);
  observer_.observe(world, 0, seen_);
  std::copy(seen_.depth.begin(), seen_.depth.end(), depth_.begin() + std::ptrdiff_t(i * seen_.depth.size()));
  std::copy(seen_.desired_force.begin(), seen_.desired_force.end(), desired_force_.begin() + std::ptrdiff_t(2 * i));
  goal_distance_m_[i] = distance_to_goal_m(world.state());

  // the expert's action and labels for the same state
  const double top_mps = world.spec().platform.max_speed_mps;
  const sim::VelocityCommand c = expert_.command(world);
  expert_action_[2 * i] = float(c.forward_mps / top_mps);
  expert_action_[2 * i + 1] = float(c.left_mps / top_mps);
  const expert::FrameLabels labels = expert_.label(world, 0, perception_);
  put2(&social_force_[2 * i], labels.social_force);
  put2(&velocity_mps_[2 * i], labels.velocity);
}

}  // namespace socnav::python
