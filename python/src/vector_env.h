#pragma once
/// @file
/// N independent episodes of the simulator stepped together, for learners written in
/// Python (the `socnav.VectorEnv` of module.cpp; no Python in this file). Each
/// environment owns a world; one observation builder renders them all. Observations,
/// rewards, flags and labels live in contiguous buffers that the Python side exposes as
/// numpy arrays without copying; each step overwrites them.
///
/// Episodes: environment i plays scenario i % scenarios; its k-th episode since the last
/// seeded reset has seed Rng::derive(Rng::derive(seed, i), k), so one environment's
/// episodes do not depend on how many environments run beside it.
///
/// Autoreset (Gymnasium 1.0's "next step" mode): the step that ends an episode returns its
/// last observation; the next `step` resets that environment instead of stepping it
/// (its action is ignored, its reward is 0 and both flags are false).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "socnav/eval/metrics.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sensors/observation.h"
#include "socnav/sim/episode.h"

namespace socnav::python {

/// The reward of one step, from the state before (b) and after (a) it:
///   progress_per_m * (|goal - p_b| - |goal - p_a|)     (the distance to the goal gained)
/// + goal_bonus                   when the step reaches the goal
/// - collision_penalty * (contacts begun during the step, pedestrians and walls)
/// The progress term is 0 when the state is not finite (a numerical error).
struct RewardConfig {
  double progress_per_m = 1.0;
  double goal_bonus = 1.0;
  double collision_penalty = 1.0;

  /// Throws socnav::Error naming the field when one is negative or not finite.
  void validate() const;
};

struct VectorEnvConfig {
  /// Scenario names or files; environment i plays scenarios[i % size].
  std::vector<std::string> scenarios;
  int num_envs = 1;
  std::uint64_t seed = 0;
  /// Folder with sim/, platforms/, scenarios/ and sensors/.
  std::string configs_dir;
  std::string sim_config = "paper";
  std::string sensor_config = "paper";
  /// Platform preset; empty: each scenario's own.
  std::string platform;
  RewardConfig reward;

  /// Throws socnav::Error naming the field.
  void validate() const;
};

class VectorEnv {
 public:
  /// Loads every scenario; throws socnav::Error (one line) for a bad config.
  explicit VectorEnv(const VectorEnvConfig& config);

  /// Restarts every environment at its first episode from `seed` (or, without one, at
  /// its next episode) and writes the observations and labels. `episode_seeds`, when not
  /// empty (one per environment), are the seeds of the episodes this reset starts instead
  /// (a scenario's test seeds); the episodes after them follow the derived seeds.
  /// Throws socnav::Error for a start that would end the episode at once
  /// (`sim::require_valid_start`) or a wrong number of episode seeds.
  void reset(std::optional<std::uint64_t> seed, const std::vector<std::uint64_t>& episode_seeds = {});

  /// Steps every environment with its row of `actions` (num_envs x 2, row-major, the
  /// data set's action: velocity in the robot frame / the platform's top speed).
  /// Throws socnav::Error naming the first row that is not finite.
  void step(const double* actions);

  /// After close(), reset and step throw socnav::Error; the buffers stay readable.
  void close() { closed_ = true; }
  bool closed() const { return closed_; }

  int num_envs() const { return int(envs_.size()); }
  /// The robot environment `i` drives (each scenario's own unless the config names one).
  const sim::PlatformSpec& platform(std::size_t i) const { return envs_.at(i).world.spec().platform; }
  /// Depth readings lie in [0, depth_far_m]; 0 is no return.
  double depth_far_m() const { return observer_.config().camera.far_m; }
  const sensors::CameraConfig& camera() const { return observer_.config().camera; }
  const std::string& configs_dir() const { return config_.configs_dir; }
  int width_px() const { return observer_.width(); }
  int height_px() const { return observer_.height(); }
  const std::vector<std::string>& scenario_names() const { return scenario_names_; }
  /// The fixed test seeds of every scenario, in `scenario_names` order.
  const std::vector<std::vector<std::uint64_t>>& test_seeds() const { return test_seeds_; }

  // the buffers (num_envs rows each), valid until the next reset or step
  float* depth() { return depth_.data(); }                  ///< height x width metres per env, 0 = no return
  float* desired_force() { return desired_force_.data(); }  ///< 2 per env, robot frame
  double* rewards() { return rewards_.data(); }
  std::uint8_t* terminated() { return terminated_.data(); }      ///< goal, collision or numerical error
  std::uint8_t* truncated() { return truncated_.data(); }        ///< the scenario's time limit
  float* expert_action() { return expert_action_.data(); }       ///< the expert's command / top speed
  float* social_force() { return social_force_.data(); }         ///< the expert's label (visible neighbours)
  float* velocity_mps() { return velocity_mps_.data(); }         ///< robot frame
  double* goal_distance_m() { return goal_distance_m_.data(); }  ///< robot centre to its goal
  std::uint64_t* episode_seed() { return episode_seed_.data(); }
  std::int64_t* scenario_index() { return scenario_index_.data(); }
  /// The metrics of episodes that ended in the last step (empty for the others).
  const std::vector<std::optional<eval::EpisodeMetrics>>& finished() const { return finished_; }

 private:
  struct Env {
    sim::World world;
    std::size_t scenario = 0;
    std::uint64_t stream = 0;  ///< Rng::derive(seed, i)
    std::uint64_t episode = 0;
    bool needs_reset = true;
    sim::Trajectory trajectory;
  };

  void begin_episode(std::size_t i, std::optional<std::uint64_t> seed = std::nullopt);
  void advance(std::size_t i, const double* action);
  void write_observation(std::size_t i);

  VectorEnvConfig config_;
  std::vector<std::string> scenario_names_;
  std::vector<std::vector<std::uint64_t>> test_seeds_;
  std::vector<Env> envs_;
  sensors::ObservationBuilder observer_;
  expert::SocialForceExpert expert_;
  expert::Perception perception_;
  eval::MetricsConfig metrics_;
  sensors::Observation seen_;

  std::vector<float> depth_, desired_force_, expert_action_, social_force_, velocity_mps_;
  std::vector<double> rewards_, goal_distance_m_;
  std::vector<std::uint8_t> terminated_, truncated_;
  std::vector<std::uint64_t> episode_seed_;
  std::vector<std::int64_t> scenario_index_;
  std::vector<std::optional<eval::EpisodeMetrics>> finished_;
  bool closed_ = false;
};

}  // namespace socnav::python
