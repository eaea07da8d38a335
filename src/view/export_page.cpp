#include <strings.h>

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "assets.h"
#include "socnav/view/server.h"

namespace socnav::view {

namespace {

std::string base64(const std::string& bytes) {
  static const char* const kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

/// `page` with `line` (which must be there) replaced by `by`.
std::string replaced(std::string page, const std::string& line, const std::string& by) {
  const std::size_t at = page.find(line);
  if (at == std::string::npos) throw Error("the viewer page has no '" + line + "' to fill (a build error)");
  return page.replace(at, line.size(), by);
}

/// Keeps a `</script` inside the viewer's own script from ending the element around it.
std::string script_safe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 7 < text.size() && text[i + 1] == '/' &&
        strncasecmp(text.c_str() + i + 2, "script", 6) == 0) {
      out += '\\';
    }
  }
  return out;
}

/// JSON for a script element: every '<' as \u003c, so that no text in it (a folder
/// named "<!--<script>", say) can open a comment or end the element. Outside strings JSON
/// has no '<'.
std::string json_in_script(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string export_page(const EvaluatedRun& run, const std::vector<std::string>& episodes) {
  nlohmann::json table = nlohmann::json::parse(run.episodes_json());
  nlohmann::json chosen = nlohmann::json::array(), data = nlohmann::json::object(), frames = nlohmann::json::object();
  for (const std::string& name : episodes) {
    const EpisodeEntry& e = run.find(name);
    if (data.contains(e.id)) continue;
    for (const nlohmann::json& row : table.at("episodes")) {
      if (row.at("id") == e.id) chosen.push_back(row);
    }
    data[e.id] = nlohmann::json::parse(run.episode_json(e.id));
    nlohmann::json depth = nlohmann::json::array(), rgb = nlohmann::json::array();
    const std::size_t steps = data[e.id].at("steps").size();
    for (std::size_t k = 0; k < steps; ++k) {
      depth.push_back(base64(run.frame(e.id, int(k), FrameKind::Depth)));
      rgb.push_back(base64(run.frame(e.id, int(k), FrameKind::Rgb)));
    }
    frames[e.id] = {{"depth", std::move(depth)}, {"rgb", std::move(rgb)}};
  }
  table["episodes"] = std::move(chosen);
  const nlohmann::json embedded = {
      {"episodes", std::move(table)}, {"episode_data", std::move(data)}, {"frames", std::move(frames)}};
  std::string page(assets::index_html);
  page = replaced(page, "<link rel=\"stylesheet\" href=\"viewer.css\">",
                  "<style>\n" + std::string(assets::viewer_css) + "\n</style>");
  page = replaced(page, "<!--SOCNAV_DATA-->",
                  "<script>window.SOCNAV_DATA = " + json_in_script(embedded.dump()) + ";</script>");
  page = replaced(page, "<script src=\"viewer.js\"></script>",
                  "<script>\n" + script_safe(std::string(assets::viewer_js)) + "\n</script>");
  return page;
}

}  // namespace socnav::view
