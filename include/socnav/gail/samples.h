#pragma once
/// @file
/// An iteration's sampled steps as GAIL's updates read them (LibTorch; gail.h has none).

#include <torch/torch.h>

#include <vector>

#include "socnav/learn/critic.h"
#include "socnav/rollout/engine.h"

namespace socnav::gail {

struct Samples {
  /// What the critic judges: depth, desired force and the action the robot executed (the
  /// Gaussian draw brought within the unit disc, rollout::executed_action), since every
  /// expert label lies there and an out-of-range draw would give the policy away.
  learn::PairTensors pairs;
  /// What TRPO's likelihood ratios read: the Gaussian draws themselves, N x 2.
  torch::Tensor drawn_action;
  /// What the value network knows besides the image and the desired force, N x 2: the
  /// step's place in its world's fixed horizon, and the robot's distance to its goal
  /// before the step in units of 10 m. The policy sees neither; the value network may
  /// (it only lowers the variance of the advantages): without the distance, the cost of
  /// every step still to come is a guess, and a slower policy looks no worse.
  torch::Tensor value_inputs;
  std::vector<bool> collision, episode_end;
  /// The world (index into the run's worlds) each step was sampled in.
  std::vector<std::size_t> world;
  /// Closest robot-pedestrian centre distance after each step (infinite without
  /// pedestrians), and how much closer to its goal each step brought the robot.
  std::vector<double> min_dist_m, progress_m;
  /// The sampler's trunk features of `pairs.image`, N x F, where every step kept them
  /// (StepRecord::image_features); undefined otherwise.
  torch::Tensor image_features;
};

/// The steps of `results` laid end to end; `horizon_steps[w]` is world w's horizon in
/// control steps, `height` x `width` the depth frames' size.
Samples gather_samples(const std::vector<rollout::EpisodeResult>& results, const std::vector<int>& horizon_steps,
                       int height, int width);

}  // namespace socnav::gail
