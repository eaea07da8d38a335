#pragma once
/// @file
/// Writing files so that nothing is ever lost or half-written: content goes to a
/// temporary file beside the target, which is renamed over it only on success.

#include <functional>
#include <string>

namespace socnav {

/// Writes `content` to `path` atomically; creates missing parent folders.
void write_file_atomically(const std::string& path, const std::string& content);

/// Calls `write(temporary_path)`, then renames the temporary file to `path`. If `write`
/// throws, the temporary file is removed and `path` is untouched.
void replace_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Reads a whole file; throws socnav::Error naming it when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace socnav
