#pragma once
// A policy file from a seeded, untrained generator, for the deploy tests.

#include <unistd.h>

#include <filesystem>
#include <string>

#include "socnav/deploy/policy_file.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/sim/config.h"

namespace socnav::deploy::testing {

/// A folder of this process's own (test programs running at once do not meet), removed
/// when the process ends.
struct TempFolder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("socnav_deploy_" + std::to_string(getpid()));
  TempFolder() { std::filesystem::create_directories(path); }
  ~TempFolder() { std::filesystem::remove_all(path); }
};

inline std::string temp_path(const std::string& name) {
  static const TempFolder folder;
  return (folder.path / name).string();
}

inline sim::PlatformSpec platform(const std::string& name) {
  return sim::load_platform(sim::ConfigPaths{SOCNAV_CONFIGS_DIR}.platform(name));
}

/// A checkpoint of a generator seeded with `seed`; with `action_bias`, the action head's
/// output bias is set to it (a policy that always asks for more than the platform allows).
inline std::string make_checkpoint(const std::string& name, std::uint64_t seed = 1, float action_bias = 0.0f) {
  torch::manual_seed(seed);
  learn::Generator g(learn::GeneratorConfig{});
  if (action_bias != 0.0f) {
    torch::NoGradGuard no_grad;
    for (auto& p : g->named_parameters()) {
      if (p.key() == "action_out.bias") p.value().fill_(action_bias);
    }
  }
  learn::CheckpointMeta meta;
  meta.epoch = 3;
  meta.config = "epochs: 3\n";
  const std::string path = temp_path(name + ".pt");
  learn::save_checkpoint(path, g, nullptr, meta);
  return path;
}

inline ExportRequest export_request(const std::string& checkpoint, const std::string& out,
                                    const std::string& platform_name = "turtlebot3_waffle") {
  ExportRequest r;
  r.checkpoint = checkpoint;
  r.out = out;
  r.platform = platform(platform_name);
  r.software = "socnav test";
  return r;
}

}  // namespace socnav::deploy::testing
