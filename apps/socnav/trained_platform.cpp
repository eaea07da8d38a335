#include "trained_platform.h"

#include <fmt/format.h>

#include "socnav/core/config.h"
#include "socnav/core/error.h"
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

}  // namespace socnav::app
