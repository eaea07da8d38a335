#include "socnav/sim/recording.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "socnav/core/error.h"

namespace socnav::sim {
namespace {

struct Row {
  long frame = 0, id = 0;
  Vec2 position_m = Vec2::Zero();
};

[[noreturn]] void fail(const std::string& source, long line, const std::string& what) {
  throw Error(source + ":" + std::to_string(line) + ": " + what);
}

double number(const std::string& field, const char* column, const std::string& source, long line) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0')
    fail(source, line, std::string(column) + " '" + field + "' is not a number");
  if (!std::isfinite(v) || errno == ERANGE) fail(source, line, std::string(column) + " '" + field + "' is not finite");
  return v;
}

long whole_number(const std::string& field, const char* column, const std::string& source, long line) {
  const double v = number(field, column, source, line);
  // frame numbers and ids are counts; 1e15 keeps the cast to long exact
  if (v != std::floor(v) || std::abs(v) > 1e15)
    fail(source, line, std::string(column) + " '" + field + "' is not a whole number");
  return static_cast<long>(v);
}

/// Reads the row on `text` into `row`; false for a blank line.
bool parse_row(const std::string& text, const std::string& source, long line, Row& row) {
  std::istringstream fields(text);
  std::vector<std::string> f;
  for (std::string s; fields >> s && f.size() < 4;) f.push_back(s);
  if (f.empty()) return false;
  if (f.size() < 4) fail(source, line, "expected at least 4 columns (frame id x y), found " + std::to_string(f.size()));
  row.frame = whole_number(f[0], "frame", source, line);
  row.id = whole_number(f[1], "pedestrian id", source, line);
  row.position_m = {number(f[2], "x", source, line), number(f[3], "y", source, line)};
  return true;
}

/// Rows grouped by person, each in frame order; a second row for one (frame, id) is an error.
std::map<long, std::map<long, Vec2>> read_rows(std::istream& in, const std::string& source) {
  std::map<long, std::map<long, Vec2>> by_id;
  std::map<std::pair<long, long>, long> first_line;
  std::string text;
  Row row;
  for (long line = 1; std::getline(in, text); ++line) {
    if (!parse_row(text, source, line, row)) continue;
    const auto [it, fresh] = first_line.emplace(std::make_pair(row.frame, row.id), line);
    if (!fresh) {
      fail(source, line,
           "pedestrian " + std::to_string(row.id) + " appears twice in frame " + std::to_string(row.frame) +
               " (first on line " + std::to_string(it->second) + ")");
    }
    by_id[row.id][row.frame] = row.position_m;
  }
  if (in.bad()) throw Error(source + ": read error");
  if (by_id.empty()) throw Error(source + ": no rows (expected 'frame id x y' per line)");
  return by_id;
}

/// The most common gap between one person's consecutive frames; ties go to the smaller gap,
/// the finer annotation rate.
long most_common_gap(const std::map<long, std::map<long, Vec2>>& by_id, const std::string& source) {
  std::map<long, long> count;
  for (const auto& [id, frames] : by_id) {
    for (auto a = frames.begin(), b = std::next(a); b != frames.end(); ++a, ++b) ++count[b->first - a->first];
  }
  if (count.empty()) throw Error(source + ": no pedestrian appears in two frames, so the frame step cannot be derived");
  return std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  if (v.size() % 2 == 1) return v[half];
  return 0.5 * (v[half] + *std::max_element(v.begin(), v.begin() + half));
}

RecordedPerson make_pedestrian(long id, const std::map<long, Vec2>& frames, long first_frame, long frame_step) {
  RecordedPerson p;
  p.id = id;
  for (const auto& [frame, position_m] : frames) {
    p.track.push_back({frame, static_cast<double>(frame - first_frame) / frame_step * kFramePeriodS, position_m});
  }
  // a skipped frame makes a longer piece over a longer time: its speed stays right
  std::vector<double> speeds_mps;
  for (std::size_t k = 1; k < p.track.size(); ++k) {
    const double piece_m = (p.track[k].position_m - p.track[k - 1].position_m).norm();
    p.path_m += piece_m;
    speeds_mps.push_back(piece_m / (p.track[k].t_s - p.track[k - 1].t_s));
  }
  p.preferred_speed_mps = median(speeds_mps);
  return p;
}

}  // namespace

double Recording::duration_s() const {
  return static_cast<double>(frames.back() - frames.front()) / frame_step * kFramePeriodS;
}

Recording parse_recording(std::istream& in, const std::string& source) {
  const auto by_id = read_rows(in, source);
  Recording r;
  r.source = source;
  r.frame_step = most_common_gap(by_id, source);
  // the distinct frames and how many people each shows
  std::map<long, int> people;
  for (const auto& [id, frames] : by_id) {
    for (const auto& entry : frames) ++people[entry.first];
  }
  for (const auto& [frame, n] : people) {
    r.frames.push_back(frame);
    r.people_per_frame.push_back(n);
  }
  for (const auto& [id, frames] : by_id)
    r.pedestrians.push_back(make_pedestrian(id, frames, r.frames.front(), r.frame_step));
  return r;
}

Recording load_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the recording (" + std::strerror(errno) + ")");
  return parse_recording(in, path);
}

Recording transformed(Recording r, double rotate_rad, const Vec2& translate_m) {
  for (RecordedPerson& p : r.pedestrians) {
    for (TrackPoint& q : p.track) q.position_m = rotate(q.position_m, rotate_rad) + translate_m;
  }
  return r;
}

}  // namespace socnav::sim
