#pragma once
/// @file
/// Checkpoints of the generator: parameters, optimizer state and what made them
/// (configuration text, data set fingerprint, epoch, loss history), in one file written
/// atomically. Loading validates the format and the model's shape and throws
/// socnav::Error on a corrupt, foreign or mismatched file.

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "socnav/learn/generator.h"

namespace socnav::learn {

struct CheckpointMeta {
  std::string kind = "bc";  ///< what trained it
  std::int64_t epoch = 0;
  std::string config;  ///< the training config's YAML text
  std::string data_fingerprint;
  /// What the data set the policy learned from was recorded with: the robot platform
  /// (YAML, the layout of configs/platforms) and the sensor config (YAML). Empty when
  /// unknown: a checkpoint of an older socnav, or a data set of several platforms.
  std::string platform, sensor_config;
  GeneratorConfig model;
  /// Rows of numbers the trainer keeps (its loss history).
  std::vector<std::vector<double>> history;
  double best_eval = 0.0;
  std::int64_t best_epoch = 0;
  /// A run stopped inside epoch `epoch + 1`: the training batches done in it and their
  /// rows of numbers (losses), so that a resumed run gives the same epoch statistics.
  std::int64_t batch = 0;
  std::vector<std::vector<double>> partial;
};

/// What a trainer keeps beside the generator in the same file (GAIL: its critic, value
/// network and their optimizers), written and read under the trainer's own keys.
using ExtraWriter = std::function<void(torch::serialize::OutputArchive&)>;
using ExtraReader = std::function<void(torch::serialize::InputArchive&)>;

void save_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                     const CheckpointMeta& meta, const ExtraWriter& extra = {});

/// Reads only the metadata (the model's size among it).
CheckpointMeta read_checkpoint_meta(const std::string& path);

/// Loads parameters (and the optimizer's state when given) into `model`, which must have
/// the checkpoint's shape; returns the metadata.
/// `extra` reads what `save_checkpoint`'s `extra` wrote; a missing or misfitting entry is an error naming the file.
CheckpointMeta load_checkpoint(const std::string& path, Generator& model, torch::optim::Optimizer* optimizer,
                               const ExtraReader& extra = {});

/// A new generator built and loaded from a checkpoint.
Generator load_generator(const std::string& path);

}  // namespace socnav::learn
