#pragma once
/// @file
/// What a generator checkpoint records besides its weights, readable without LibTorch in
/// the reader's translation unit (the commands that only ask what a checkpoint is: its
/// platform, whether GAIL's best is the BC start). checkpoint.h writes and loads them.

#include <cstdint>
#include <string>
#include <vector>

#include "socnav/learn/generator_config.h"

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

/// Reads only the metadata (the model's size among it).
CheckpointMeta read_checkpoint_meta(const std::string& path);

}  // namespace socnav::learn
