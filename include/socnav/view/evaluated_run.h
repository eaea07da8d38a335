#pragma once
/// @file
/// An evaluation as `socnav view` shows it: every episode of every policy (the test seeds
/// and, where evaluated, the randomized ones), each episode's recorded states, and the
/// robot's camera frame at any step, rendered again from the recorded poses by the same
/// scene builder and camera as the rollout that recorded them.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "socnav/core/error.h"

namespace socnav::view {

/// A request for something the run does not hold (an unknown episode, a step out of
/// range): the client's mistake, not the server's.
class NotFound : public Error {
 public:
  using Error::Error;
};

enum class FrameKind { Depth, Rgb };

/// One evaluated episode, as the table lists it. `id` is SET/POLICY/SCENARIO/SEED.
struct EpisodeEntry {
  std::string id, set, policy, scenario, seed, outcome;
  int collisions = 0, steps = 0;
  double min_dist_m = 0.0;
  /// Negative when the goal was not reached.
  double travel_time_s = -1.0;
};

class EvaluatedRun {
 public:
  /// An evaluation folder (summary.json, episodes.csv, trajectories/, random/), or a run
  /// folder holding one as eval/. Throws socnav::Error naming what is missing or broken.
  explicit EvaluatedRun(const std::string& dir, const std::string& configs_dir);
  ~EvaluatedRun();
  EvaluatedRun(EvaluatedRun&&) noexcept;

  /// The evaluation folder, or the trajectory file shown alone.
  const std::string& dir() const;
  const std::vector<EpisodeEntry>& episodes() const;
  /// The episode `id` names (NotFound if none).
  const EpisodeEntry& episode(const std::string& id) const;
  /// The episode named POLICY/SCENARIO/SEED in the test seeds or else the randomized
  /// ones, or SET/POLICY/SCENARIO/SEED (NotFound if none).
  const EpisodeEntry& find(const std::string& name) const;

  /// The episode table: what `/api/episodes` serves (format in docs/view.md).
  const std::string& episodes_json() const;
  /// One episode's states, actions and outcome: what `/api/episode` serves.
  std::string episode_json(const std::string& id) const;
  /// The robot's camera frame before step `step` of episode `id`: width * height float32
  /// metres (little-endian, row 0 at the top) or width * height * 3 RGB bytes. Throws
  /// NotFound for a step outside [0, steps]. Safe to call from several threads.
  std::string frame(const std::string& id, int step, FrameKind kind) const;
  /// Frames are width x height pixels.
  int width_px() const;
  int height_px() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::view
