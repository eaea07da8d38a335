#pragma once
/// @file
/// What `socnav model info` reports about the generator, without LibTorch in the header.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "socnav/learn/generator_config.h"

namespace socnav::learn {

struct ModelInfo {
  GeneratorConfig config;
  std::int64_t parameters = 0;
  std::vector<std::pair<std::string, std::int64_t>> parameters_by_layer;
  std::int64_t flops = 0;
  /// Median single-sample forward time on `threads` threads.
  double latency_ms = 0.0;
  int latency_runs = 0;
};

ModelInfo describe(const GeneratorConfig& config, int threads);
ModelInfo describe_checkpoint(const std::string& path, int threads);

}  // namespace socnav::learn
