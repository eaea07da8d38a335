#pragma once
/// @file
/// The trajectory file (JSON, schema in docs/formats.md): what `socnav simulate` writes.

#include <string>

#include "socnav/sim/episode.h"

namespace socnav::eval {

/// The trajectory as JSON text; the same trajectory always gives the same bytes.
std::string trajectory_to_json(const sim::Trajectory& trajectory);

/// Writes the JSON atomically (temporary file, then rename).
void write_trajectory(const std::string& path, const sim::Trajectory& trajectory);

}  // namespace socnav::eval
