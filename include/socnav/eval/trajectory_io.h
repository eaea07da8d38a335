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

/// Reads what `write_trajectory` wrote (version 1, without actions, or 2). Throws
/// socnav::Error with one line naming `path` and the first thing wrong: not JSON, another
/// format or version, a missing, mistyped or non-finite value, a step whose agents differ
/// from the file's, more agents or steps than a recording can have.
sim::Trajectory trajectory_from_json(const std::string& text, const std::string& path);
sim::Trajectory read_trajectory(const std::string& path);

}  // namespace socnav::eval
