#pragma once
/// @file
/// Behavior cloning of the generator from the expert data set (the paper's Sec. III-A):
/// RMSprop, a step learning-rate schedule, a weighted sum of the action and social-force
/// losses. Streams batches from the HDF5 file, reports per-epoch losses of both tasks on
/// the training and held-out splits, saves checkpoints atomically, and resumes an
/// interrupted run exactly where it stopped.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "socnav/learn/generator_config.h"

namespace socnav::learn {

struct BcConfig {
  GeneratorConfig model;
  double learning_rate = 1e-4;
  /// RMSprop's smoothing constant (LibTorch's default 0.99; Keras uses 0.9).
  double rmsprop_alpha = 0.99;
  /// The learning rate is multiplied by `decay_factor` every `decay_every_epochs` epochs.
  int decay_every_epochs = 20;
  double decay_factor = 0.9;
  /// loss = action_weight * action MSE + social_force_weight * social-force MSE
  double action_weight = 1.0;
  double social_force_weight = 1.0;
  int epochs = 200;
  int batch_size = 64;
  std::uint64_t seed = 1;
  /// LibTorch threads (intra-op); results are reproducible for a fixed count.
  int threads = 2;
  int checkpoint_every_epochs = 20;
  /// Pairs shuffled together; a split that fits is read once and kept in memory.
  int shuffle_buffer = 16384;
  /// The YAML text the config came from (kept in checkpoints).
  std::string source;
};

/// Reads configs/train/bc_*.yaml; errors name the file and key.
BcConfig load_bc_config(const std::string& path);

/// The learning rate in `epoch` (0-based): learning_rate * decay_factor^floor(epoch / decay_every_epochs).
double learning_rate_at(const BcConfig& config, int epoch);

/// Mean and standard deviation over an epoch's batches.
struct LossStats {
  double mean = 0.0;
  double std = 0.0;
};

struct EpochMetrics {
  int epoch = 0;  ///< 1-based: the number of epochs done
  double learning_rate = 0.0;
  LossStats train_action, train_social_force, train_total;
  LossStats eval_action, eval_social_force, eval_total;
  double seconds = 0.0;
};

struct BcOptions {
  bool resume = false;
  /// Called after every epoch with the whole history so far.
  std::function<void(const std::vector<EpochMetrics>&)> on_epoch;
  /// Polled after every epoch; true stops the run (resume continues it).
  std::function<bool()> should_stop;
};

struct BcSummary {
  bool complete = false;
  std::vector<EpochMetrics> history;
  int best_epoch = 0;
  double best_eval_total = 0.0;
  std::int64_t train_pairs = 0, eval_pairs = 0;
  /// Training throughput over this run's epochs.
  double train_samples_per_s = 0.0;
};

/// Trains into `out_dir`: metrics.csv, last.pt (every epoch), best.pt (lowest held-out
/// loss), epoch_NNNN.pt (every checkpoint_every_epochs), config.yaml.
BcSummary train_bc(const BcConfig& config, const std::string& data_path, const std::string& out_dir,
                   const BcOptions& options = {});

/// Writes the history as CSV (atomically).
void write_metrics_csv(const std::string& path, const std::vector<EpochMetrics>& history);

}  // namespace socnav::learn
