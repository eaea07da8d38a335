#pragma once
// The observation contract a checkpoint was trained under (recorded from its data set):
// the robot platform and the camera, and the ones a command runs it with.

#include <optional>
#include <string>
#include <vector>

#include "socnav/sensors/camera.h"
#include "socnav/sim/config.h"

namespace socnav::app {

/// The platform `checkpoint` records; nullopt when it records none (an older socnav).
std::optional<sim::PlatformSpec> recorded_platform(const std::string& checkpoint);

/// The platform to run `checkpoints` on: `given` (a preset or YAML file) when set, refused
/// with one line when a checkpoint was trained for another; else the one they record,
/// refused when two disagree; nullopt when neither says.
std::optional<sim::PlatformSpec> platform_for(const std::vector<std::string>& checkpoints, const std::string& given,
                                              const sim::ConfigPaths& paths);

/// A sensor config to run policies with, its YAML text (what summaries record) and where
/// it came from ("--sensor-config X", a checkpoint's path, or the preset by default).
struct ChosenSensors {
  sensors::SensorConfig config;
  std::string yaml, source;
};

/// The sensor config to run `checkpoints` with: `given` (a preset or YAML file) when set,
/// refused with one line when its frames differ from a checkpoint's camera (size, field of
/// view, depth range; other noise is used with a warning); else the one they record,
/// refused when two disagree; else `fallback`, a preset.
ChosenSensors sensors_for(const std::vector<std::string>& checkpoints, const std::string& given,
                          const sim::ConfigPaths& paths, const std::string& fallback = "paper");

}  // namespace socnav::app
