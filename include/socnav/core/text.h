#pragma once
/// @file
/// Small text helpers for messages users read.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace socnav {

/// Edits (insert, delete, replace, swap of two neighbours) that turn `a` into `b`: how
/// close a typo is to what was meant, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` if it is near enough to be a typo of it (fewer than
/// word.size() / `share` + 1 edits, at least 2), else "": the one "did you mean" rule.
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates, std::size_t share = 3);

/// The shortest decimal text that reads back as exactly `v` (0.26, not 0.26000000000000001),
/// for files that must round-trip and people read.
std::string exact_number(double v);

/// A YAML config's `text` with its top-level `seed:` line (the first at column 0) set to
/// `seed`, followed by `# why`, or such a line appended where there is none: the config a
/// run stores then says which seed it ran with.
std::string with_seed(const std::string& text, std::uint64_t seed, const std::string& why);

}  // namespace socnav
