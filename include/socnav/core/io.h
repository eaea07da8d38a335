#pragma once
/// @file
/// Writing files so that nothing is ever lost or half-written: content goes to a
/// temporary file beside the target, which is renamed over it only on success.

#include <cstdint>
#include <functional>
#include <string>

namespace socnav {

/// No file socnav reads whole is this large (a paper-scale policy file is about 2 MB).
constexpr std::uint64_t kMaxFileBytes = std::uint64_t(1) << 30;

/// Writes `content` to `path` atomically; creates missing parent folders.
void write_file_atomically(const std::string& path, const std::string& content);

/// Calls `write(temporary_path)`, then renames the temporary file to `path`. If `write`
/// throws, the temporary file is removed and `path` is untouched.
void replace_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Reads a whole regular file of at most `max_bytes`; throws socnav::Error naming it when
/// it cannot be read, is not a regular file (a device such as /dev/zero) or is larger.
std::string read_file(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);

}  // namespace socnav
