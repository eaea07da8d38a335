#pragma once
/// @file
/// The closed loop: the robot's camera renders a frame, the policy turns it and the
/// desired force into a command, the world steps. Episodes run on worker threads, each
/// advancing a block of episodes in lockstep with its own worlds, observation builders and
/// policy copy, deciding for the whole block in one forward pass (learned policies infer on
/// one LibTorch thread per worker). An episode's result depends on its scenario and seed
/// and, by rounding only, on the episodes batched beside it (the chunk of requests it falls
/// in: RolloutOptions::block_episodes); never on the thread count or on the MPI ranks
/// sharing the requests. Each step keeps what GAIL needs, so sampling and evaluation share
/// this one engine.

#include <cstdint>
#include <functional>
#include <vector>

#include "socnav/dist/communicator.h"
#include "socnav/rollout/policy.h"
#include "socnav/sensors/camera.h"
#include "socnav/sim/episode.h"

namespace socnav::rollout {

struct EpisodeRequest {
  std::size_t world = 0;  ///< index into the engine's world specs
  std::uint64_t seed = 0;
};

/// One control step: what the policy saw and did, and what followed.
struct StepRecord {
  sensors::Observation observation;  ///< before the step (depth empty for blind policies)
  Decision decision;
  /// Closest robot-pedestrian centre distance after the step, metres.
  double min_dist_m = 0.0;
  /// The robot's distance to its goal before the step, and how much closer the step
  /// brought it, metres.
  double goal_distance_m = 0.0, progress_m = 0.0;
  /// The step ended the episode (goal, collision, timeout or numerical error).
  bool done = false;
  /// The robot touched a pedestrian or a wall during the step.
  bool collision = false;
  /// The episode ended by its own rule (goal or collision) rather than by the timeout:
  /// what follows is an absorbing state, not a cut-off trajectory.
  bool absorbing = false;
  /// The policy's image features of the observation, where it keeps them
  /// (`Policy::image_features`); empty otherwise.
  std::vector<float> image_features;
};

struct EpisodeResult {
  EpisodeRequest request;
  sim::Trajectory trajectory;
  std::vector<StepRecord> steps;  ///< only with `keep_steps`
};

struct RolloutOptions {
  int threads = 1;
  /// Episodes each worker advances in lockstep, rendering their frames and deciding for
  /// all of them in one forward pass (1: one episode at a time). The requests are cut into
  /// chunks of `chunk_blocks` x `block_episodes` consecutive ones; a worker runs a chunk as
  /// one block whose ending episodes leave their slot to the chunk's next. The chunks do
  /// not depend on the thread or rank count, so neither do the results. The default is
  /// measured (docs/benchmarks.md, rollout_bench).
  int block_episodes = 8;
  int chunk_blocks = 2;
  /// Keep every step's observation and decision (GAIL; the evaluation needs only trajectories).
  bool keep_steps = false;
  /// Record every step's action and the expert's label in the same state into the
  /// trajectory (the evaluation's, for `socnav view`).
  bool record_actions = false;
  /// Called after every finished episode with (done, total) of this rank's share.
  std::function<void(std::size_t, std::size_t)> on_progress;
  /// Polled between episodes; true stops the run early (unstarted episodes are left out).
  std::function<bool()> should_stop;
  /// MPI ranks sharing the requests (request i runs on rank i mod size); null: this
  /// process alone. A stop on any rank stops all: every rank then gets no result.
  const dist::Communicator* ranks = nullptr;
  /// With ranks: every rank receives every result (GAIL's update needs them all), or
  /// only rank 0 does (the evaluation, which rank 0 writes); the others get none.
  bool results_on_every_rank = true;
};

/// Runs `requests` with `policy` (cloned per worker); results in request order.
std::vector<EpisodeResult> run_rollouts(const std::vector<sim::WorldSpec>& worlds, const sensors::SensorConfig& sensors,
                                        const Policy& policy, const std::vector<EpisodeRequest>& requests,
                                        const RolloutOptions& options);

}  // namespace socnav::rollout
