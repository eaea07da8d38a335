#pragma once
/// @file
/// A SimConfig as the text of a sim preset, for the presets the calibration fits.

#include <string>
#include <vector>

#include "socnav/sim/config.h"

namespace socnav::crowds {

/// `sim` as YAML in the blocks and keys of configs/sim/paper.yaml, every key that
/// sim::load_sim_config reads (numbers round-trip: sim::parse_sim_config gives `sim` back),
/// after `header_lines`, each written as a `# ` comment line.
std::string sim_preset_yaml(const sim::SimConfig& sim, const std::vector<std::string>& header_lines);

}  // namespace socnav::crowds
