#pragma once
/// @file
/// The sizes and settings of GAIL's parts (critic, value network, TRPO), without LibTorch
/// (configs and tools read them).

#include <string>

#include "socnav/core/config.h"

namespace socnav::learn {

struct ScoreNetworkConfig {
  int height_px = 50;
  int width_px = 80;
  int channels = 16;
  int hidden = 64;
  /// Width of the input merged after the image and desired force (2 for an action).
  int merged_inputs = 2;
  /// 0: the network reads the depth image through a convolution stream of its own (the
  /// paper's Fig. 5b); n > 0: it reads n image features instead, the frozen trunk of the
  /// behavior-cloning generator (fully connected layers only).
  int feature_size = 0;
  /// Depth is divided by this: train-gail sets it to its camera's far limit.
  double max_depth_m = 3.5;

  /// Throws socnav::Error naming the bad key under `prefix` ("critic.").
  void validate(const std::string& prefix) const;
};

/// Reads `channels` and `hidden` (the rest comes from the camera and the use).
ScoreNetworkConfig parse_score_network_config(const ConfigNode& node, ScoreNetworkConfig defaults);

/// What the critic and the value network read of a state besides the desired force.
enum class ImageInput {
  Depth,       ///< the depth image, through a convolution stream of its own (the paper's Fig. 5b)
  BcFeatures,  ///< the behavior-cloning generator's image features (its frozen trunk)
};

/// How the critic is kept Lipschitz, as the Wasserstein estimate needs.
enum class Lipschitz {
  Clip,             ///< every weight and bias clipped to +-clip after every step (WGAN)
  GradientPenalty,  ///< lambda (|grad D| - 1)^2 on interpolates of the two sides (WGAN-GP)
};

struct CriticConfig {
  ScoreNetworkConfig network;
  ImageInput input = ImageInput::Depth;
  Lipschitz lipschitz = Lipschitz::Clip;
  /// Clip: the range; gradient penalty: its weight lambda.
  double clip = 0.01;
  double gradient_penalty = 10.0;
  /// RMSprop (smoothing `rmsprop_alpha`: 0.9 as Keras and InfoGAIL; LibTorch's default is
  /// 0.99) or Adam (`adam_beta1`, `adam_beta2`: WGAN-GP's 0.5 and 0.9).
  bool adam = false;
  double learning_rate = 5e-5;
  double rmsprop_alpha = 0.9;
  double adam_beta1 = 0.5, adam_beta2 = 0.9;
  /// Pairs of each side per step.
  int batch_size = 128;
  /// Steps per GAIL iteration, and more of them in the first `warmup_iterations`.
  int steps = 5;
  int warmup_iterations = 10;
  int warmup_steps = 50;
  int chunk_size = 32;
};

/// Reads a `critic:` map over `defaults` (the network's input size comes from the camera).
CriticConfig parse_critic_config(const ConfigNode& node, CriticConfig defaults);

struct TrpoConfig {
  double max_kl = 0.01;
  double damping = 0.1;
  int cg_iterations = 10;
  double cg_tolerance = 1e-10;
  int line_search_steps = 10;
  double backtrack_factor = 0.5;
  /// Fisher-vector products use every n-th sample of the batch.
  int fvp_every = 5;
  int chunk_size = 100;
  /// beta of an entropy term beta * H(pi) added to the surrogate (0: none, as the
  /// references): it keeps the learned standard deviation from collapsing.
  double entropy_coefficient = 0.0;
};

/// Reads the keys of a `trpo:` map; errors name the file and key.
TrpoConfig parse_trpo_config(const ConfigNode& node);

struct ValueConfig {
  /// Its merged inputs are the time fraction of the horizon and the goal distance (gail/samples.h).
  ScoreNetworkConfig network;
  ImageInput input = ImageInput::Depth;
  /// Adam, fitted to the returns after every policy step.
  double learning_rate = 1e-3;
  int epochs = 5;
  int batch_size = 128;
  int chunk_size = 32;
};

/// Reads a `value:` map over `defaults`.
ValueConfig parse_value_config(const ConfigNode& node, ValueConfig defaults);

}  // namespace socnav::learn
