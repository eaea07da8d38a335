#include "trained_platform.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/learn/checkpoint_meta.h"

namespace socnav::app {
namespace {

bool same(const sim::PlatformSpec& a, const sim::PlatformSpec& b) { return sim::platform_yaml(a) == sim::platform_yaml(b); }

}  // namespace

std::optional<sim::PlatformSpec> recorded_platform(const std::string& checkpoint) {
  const learn::CheckpointMeta meta = learn::read_checkpoint_meta(checkpoint);
  if (meta.platform.empty()) return std::nullopt;
  return sim::parse_platform(ConfigNode::parse(meta.platform, checkpoint + " (the platform it was trained for)"));
}

std::optional<sim::PlatformSpec> platform_for(const std::vector<std::string>& checkpoints, const std::string& given,
                                              const sim::ConfigPaths& paths) {
  std::optional<sim::PlatformSpec> chosen;
  std::string chosen_by;
  if (!given.empty()) chosen = sim::load_platform(paths.platform(given)), chosen_by = "--platform " + given;
  for (const std::string& c : checkpoints) {
    const std::optional<sim::PlatformSpec> trained = recorded_platform(c);
    if (!trained) continue;
    if (!chosen) {
      chosen = trained, chosen_by = c;
      continue;
    }
    if (same(*chosen, *trained)) continue;
    if (given.empty()) {
      throw Error(fmt::format("{} was trained for platform {} but {} for {}: evaluate policies of one platform "
                              "together",
                              c, sim::platform_summary(*trained), chosen_by, sim::platform_summary(*chosen)));
    }
    throw Error(fmt::format("{} was trained for platform {}, not {}'s {}: drop --platform to run it on its own", c,
                            sim::platform_summary(*trained), chosen_by, sim::platform_summary(*chosen)));
  }
  return chosen;
}

ChosenSensors sensors_for(const std::vector<std::string>& checkpoints, const std::string& given,
                          const sim::ConfigPaths& paths, const std::string& fallback) {
  const auto load = [&](const std::string& name, const std::string& source) {
    const std::string path = paths.resolve("sensors", name);
    return ChosenSensors{sensors::load_sensor_config(path), read_file(path), source};
  };
  std::optional<ChosenSensors> chosen;
  if (!given.empty()) chosen = load(given, "--sensor-config " + given);
  for (const std::string& c : checkpoints) {
    const std::string recorded = learn::read_checkpoint_meta(c).sensor_config;
    if (recorded.empty()) continue;
    const sensors::SensorConfig trained =
        sensors::parse_sensor_config(ConfigNode::parse(recorded, c + " (the sensor config it was trained with)"));
    if (!chosen) {
      chosen = ChosenSensors{trained, recorded, c};
      continue;
    }
    const std::string frames = sensors::camera_difference(trained.camera, chosen->config.camera, false);
    if (!frames.empty()) {
      throw Error(fmt::format("{} was trained on another camera than {} ({}: its value, then the other's): {}", c,
                              chosen->source, frames,
                              given.empty() ? "evaluate policies of one camera together"
                                            : "drop --sensor-config to run it with its own"));
    }
    if (const std::string noise = sensors::camera_difference(trained.camera, chosen->config.camera); !noise.empty()) {
      spdlog::warn("{} was trained with other depth noise than {} ({}: its value, then the other's); running it "
                   "with {}'s",
                   c, chosen->source, noise, chosen->source);
    }
  }
  return chosen ? *chosen : load(fallback, fallback + " (the default)");
}

}  // namespace socnav::app
