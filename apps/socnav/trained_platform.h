#pragma once
// The robot platform a checkpoint was trained for (recorded from its data set), and the
// one a command runs it on.

#include <optional>
#include <string>
#include <vector>

#include "socnav/sim/config.h"

namespace socnav::app {

/// The platform `checkpoint` records; nullopt when it records none (an older socnav).
std::optional<sim::PlatformSpec> recorded_platform(const std::string& checkpoint);

/// The platform to run `checkpoints` on: `given` (a preset or YAML file) when set, refused
/// with one line when a checkpoint was trained for another; else the one they record,
/// refused when two disagree; nullopt when neither says.
std::optional<sim::PlatformSpec> platform_for(const std::vector<std::string>& checkpoints, const std::string& given,
                                              const sim::ConfigPaths& paths);

}  // namespace socnav::app
