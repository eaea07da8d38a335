#pragma once
/// @file
/// Small text helpers for messages users read.

#include <cstddef>
#include <string>

namespace socnav {

/// Edits (insert, delete, replace, swap of two neighbours) that turn `a` into `b`: how
/// close a typo is to what was meant, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The shortest decimal text that reads back as exactly `v` (0.26, not 0.26000000000000001),
/// for files that must round-trip and people read.
std::string exact_number(double v);

}  // namespace socnav
