#include "socnav/core/names.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "socnav/core/error.h"

namespace socnav {
namespace {

/// `text` for an error message: a control character (a NUL would end the message) as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (std::iscntrl(static_cast<unsigned char>(c))) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", unsigned(static_cast<unsigned char>(c)));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string path_name_problem(const std::string& name) {
  constexpr std::size_t kMaxLength = 64;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  const std::string allowed = "a letter or digit first, then letters, digits, '_', '.' and '-', at most " +
                              std::to_string(kMaxLength) + " characters";
  if (name.empty()) return "is empty (allowed: " + allowed + ")";
  if (name.size() > kMaxLength) return "has " + std::to_string(name.size()) + " characters (allowed: " + allowed + ")";
  if (!word(name.front()))
    return "'" + printable(name) + "' does not start with a letter or digit (allowed: " + allowed + ")";
  for (const char c : name) {
    if (!word(c) && c != '_' && c != '.' && c != '-') {
      return "'" + printable(name) + "' holds a character that cannot stand in a file name (allowed: " + allowed + ")";
    }
  }
  return "";
}

std::string path_inside(const std::string& folder, const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path base = fs::path(folder).lexically_normal();
  const fs::path whole = (base / relative).lexically_normal();
  const fs::path within = whole.lexically_relative(base);
  if (relative.find('\0') != std::string::npos || within.empty() || within == "." || *within.begin() == ".." ||
      fs::path(relative).is_absolute()) {
    throw Error("internal error: '" + printable(relative) + "' would lead out of " + folder);
  }
  return whole.string();
}

}  // namespace socnav
