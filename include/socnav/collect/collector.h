#pragma once
/// @file
/// Collecting the expert data set: randomized episodes of every scenario, the
/// social-force expert driving the robot, each recorded frame rendered from the robot's
/// camera and from pedestrians' cameras and labelled by the expert, written to one HDF5
/// file. Episodes run in parallel, on worker threads and across MPI ranks; the file's
/// content depends only on the configuration, never on the thread or rank count or on
/// interruptions (a resumed run equals an uninterrupted one).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "socnav/dist/communicator.h"
#include "socnav/sim/config.h"

namespace socnav::collect {

struct CollectConfig {
  /// Scenario names (or files); the data set's `scenario` column indexes this list.
  std::vector<std::string> scenarios;
  std::string sim_config = "paper";
  std::string sensor_config = "paper";
  /// Robot platform preset; empty: each scenario's own.
  std::string platform;
  /// Seeds every episode: episode k runs with seed Rng::derive(seed, k).
  std::uint64_t seed = 2018;
  /// Pairs in total, and how many of them are held out for evaluation (by episode).
  std::int64_t pairs = 10000;
  std::int64_t eval_pairs = 2000;
  /// Within a scenario, every n-th episode goes to the evaluation split while it has room.
  int eval_every_episodes = 5;
  /// Record every n-th control step.
  int record_every_steps = 1;
  /// Pedestrians whose cameras record in each episode, besides the robot's.
  int pedestrian_perspectives = 1;
  /// DART (Laskey et al. 2017): the robot executes the expert's command plus Gaussian
  /// noise of this standard deviation (a fraction of the platform's top speed, per axis,
  /// seeded by the episode), while every label stays the noise-free expert's. The data
  /// then holds the states a learner's own small errors lead to, and how to recover.
  /// 0 (the paper's recipe): the expert drives as it is.
  double expert_noise_std = 0.0;
  /// Worker threads simulating and rendering episodes, in [1, 256]; at most one per core
  /// is started (the data set does not depend on the count).
  int threads = 2;
  /// The YAML text the config came from (stored in the data set).
  std::string source;
};

/// The seed episode k of a collection runs with: Rng::derive(config.seed, k), moved past
/// the test seeds of its scenario, worlds[k % worlds.size()] (the config's scenarios, loaded).
std::uint64_t episode_seed(const CollectConfig& config, const std::vector<sim::WorldSpec>& worlds, std::int64_t k);

/// Reads configs/collect/*.yaml; errors name the file and key.
CollectConfig load_collect_config(const std::string& path);
/// The same from a config's text; `origin` names it in errors and is the folder relative
/// references are taken from.
CollectConfig parse_collect_config(const std::string& text, const std::string& origin);

/// The worker threads each process of a run starts: the config's count, at most one per core.
int worker_threads(const CollectConfig& config);

struct Progress {
  std::int64_t pairs = 0;
  std::int64_t target = 0;
  std::int64_t episodes = 0;
  double elapsed_s = 0.0;
};

struct CollectOptions {
  /// Continue the `.partial` file an interrupted run left.
  bool resume = false;
  /// Called after every written episode (on rank 0).
  std::function<void(const Progress&)> on_progress;
  /// Polled after every episode on rank 0 and once a round on the other ranks; true on any
  /// rank stops every rank (at the latest after the round), leaving a `.partial` file that
  /// a run with `resume` continues.
  std::function<bool()> should_stop;
  /// MPI ranks sharing the episodes (rounds of one episode per rank; rank 0 records its
  /// share too and alone writes the file, in plan order); null: this process alone. Every
  /// rank calls `collect` with the same arguments.
  const dist::Communicator* ranks = nullptr;
};

struct CollectSummary {
  bool complete = false;
  std::int64_t pairs = 0;
  std::int64_t episodes = 0;
  /// Of `pairs`, those a resumed run found in the partial file.
  std::int64_t resumed_pairs = 0;
  double seconds = 0.0;
  /// Worker threads used (in this process), and the ranks sharing the episodes.
  int threads = 0;
  int ranks = 1;
  /// Pairs per scenario (in `CollectConfig::scenarios` order) and split.
  std::vector<std::int64_t> train_pairs, eval_pairs;
};

/// Collects the data set into `out_path` (written as `out_path.partial`, renamed when
/// complete; by rank 0 only). Every rank returns rank 0's account of the run. Throws
/// socnav::Error on bad configuration or I/O failure.
CollectSummary collect(const CollectConfig& config, const sim::ConfigPaths& paths, const std::string& out_path,
                       const CollectOptions& options = {});

}  // namespace socnav::collect
