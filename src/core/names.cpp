#include "socnav/core/names.h"

#include <cctype>
#include <filesystem>

#include "socnav/core/error.h"

namespace socnav {

std::string path_name_problem(const std::string& name) {
  constexpr std::size_t kMaxLength = 64;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  const std::string allowed = "a letter or digit first, then letters, digits, '_', '.' and '-', at most " +
                              std::to_string(kMaxLength) + " characters";
  if (name.empty()) return "is empty (allowed: " + allowed + ")";
  if (name.size() > kMaxLength) return "has " + std::to_string(name.size()) + " characters (allowed: " + allowed + ")";
  if (!word(name.front()))
    return "'" + name + "' does not start with a letter or digit (allowed: " + allowed + ")";
  for (const char c : name) {
    if (!word(c) && c != '_' && c != '.' && c != '-') {
      return "'" + name + "' holds a character that cannot stand in a file name (allowed: " + allowed + ")";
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
    throw Error("internal error: '" + relative + "' would lead out of " + folder);
  }
  return whole.string();
}

}  // namespace socnav
