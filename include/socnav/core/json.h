#pragma once
/// @file
/// JSON files socnav wrote and reads back (stages.json, summary.json): parsed with their
/// nesting bounded (a file nested a million levels deep crashed the reader), and every
/// error one line naming the file.

#include <nlohmann/json.hpp>

#include <string>

namespace socnav {

/// Nothing socnav writes nests deeper.
constexpr int kMaxJsonDepth = 32;

/// The JSON text of `path`; `what` names its kind in errors ("pipeline log").
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// `text` read from `path` (for errors).
nlohmann::json parse_json(const std::string& text, const std::string& path, const std::string& what);

}  // namespace socnav
