#include "socnav/crowds/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace socnav::crowds {

using sim::Recording;
using sim::RecordedPerson;
using sim::TrackPoint;
using sim::kFramePeriodS;
namespace {

Area bounding_box(const Recording& r) {
  Area a;
  a.min_m = a.max_m = r.pedestrians.front().track.front().position_m;
  for (const RecordedPerson& p : r.pedestrians) {
    for (const TrackPoint& q : p.track) {
      a.min_m = a.min_m.cwiseMin(q.position_m);
      a.max_m = a.max_m.cwiseMax(q.position_m);
    }
  }
  return a;
}

/// Each frame's people / the area, averaged over the frames in each window.
std::vector<DensityWindow> density_windows(const Recording& r, double area_m2, double window_s) {
  std::vector<DensityWindow> windows;
  // people standing on one line have no area to be dense in
  if (!(area_m2 > 0)) return windows;
  std::vector<int> frames_in_window;
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const double t_s = static_cast<double>(r.frames[k] - r.frames.front()) / r.frame_step * kFramePeriodS;
    // a small tolerance keeps a frame at exactly 10.0 s out of rounding into the first window
    const double start_s = std::floor(t_s / window_s + 1e-9) * window_s;
    if (windows.empty() || windows.back().start_s != start_s) {
      windows.push_back({start_s, 0});
      frames_in_window.push_back(0);
    }
    windows.back().people_per_m2 += r.people_per_frame[k] / area_m2;
    ++frames_in_window.back();
  }
  for (std::size_t w = 0; w < windows.size(); ++w) windows[w].people_per_m2 /= frames_in_window[w];
  return windows;
}

std::vector<double> walkers_speeds_mps(const Recording& r) {
  std::vector<double> speeds_mps;
  for (const RecordedPerson& p : r.pedestrians) {
    if (p.track.size() >= 2) speeds_mps.push_back(p.preferred_speed_mps);
  }
  return speeds_mps;
}

Spread spread(const std::vector<double>& speeds_mps) {
  return {percentile(speeds_mps, 0.1), percentile(speeds_mps, 0.5), percentile(speeds_mps, 0.9)};
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double at = p * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

CrowdSummary summarize(const Recording& r, double window_s) {
  CrowdSummary s;
  s.frames = r.frames.size();
  s.pedestrians = r.pedestrians.size();
  s.duration_s = r.duration_s();
  s.area = bounding_box(r);
  const long people = std::accumulate(r.people_per_frame.begin(), r.people_per_frame.end(), 0L);
  s.mean_people_in_view = static_cast<double>(people) / static_cast<double>(s.frames);
  s.max_people_in_view = *std::max_element(r.people_per_frame.begin(), r.people_per_frame.end());
  s.density = density_windows(r, s.area.area_m2(), window_s);
  const std::vector<double> speeds_mps = walkers_speeds_mps(r);
  s.walkers = speeds_mps.size();
  s.walking_speed_mps = spread(speeds_mps);
  return s;
}

}  // namespace socnav::crowds
