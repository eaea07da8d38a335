#pragma once
/// @file
/// The generator network's size, without LibTorch (configs and tools read it).

#include "socnav/core/config.h"

namespace socnav::learn {

struct GeneratorConfig {
  int height_px = 50;
  int width_px = 80;
  int stem_channels = 16;
  int stream_channels = 24;
  int hidden = 128;
  /// Depth is divided by this inside the model: train-bc sets it to the far limit of the
  /// camera its data set was recorded with (the paper camera's 3.5 m otherwise).
  double max_depth_m = 3.5;
  /// Initial log standard deviation of the action distribution.
  double initial_log_std = -1.0;

  /// Throws socnav::Error naming the bad key.
  void validate() const;
};

GeneratorConfig parse_generator_config(const ConfigNode& node);

}  // namespace socnav::learn
