#include "socnav/core/json.h"

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  return parse_json(read_file(path), path, what);
}

nlohmann::json parse_json(const std::string& text, const std::string& path, const std::string& what) {
  const auto bounded = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth) {
      throw Error(path + ": not a readable " + what + " (nested deeper than " + std::to_string(kMaxJsonDepth) +
                  " levels)");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, bounded);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not a readable " + what + " (" + e.what() + ")");
  }
}

}  // namespace socnav
