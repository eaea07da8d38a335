#pragma once
/// @file
/// What a recording shows of its crowd: how many people, how dense, how fast
/// (`socnav crowds info`).

#include <vector>

#include "socnav/sim/recording.h"

namespace socnav::crowds {

/// The smallest axis-aligned box around every annotated position.
struct Area {
  Vec2 min_m = Vec2::Zero(), max_m = Vec2::Zero();
  double width_m() const { return max_m.x() - min_m.x(); }
  double height_m() const { return max_m.y() - min_m.y(); }
  double area_m2() const { return width_m() * height_m(); }
};

/// 10th, 50th and 90th percentiles (linear between neighbours).
struct Spread {
  double p10 = 0, median = 0, p90 = 0;
};

/// The mean density of one window of the recording.
struct DensityWindow {
  double start_s = 0;
  double people_per_m2 = 0;  ///< mean over the window's frames of people / the area
};

struct CrowdSummary {
  std::size_t frames = 0, pedestrians = 0;
  double duration_s = 0;
  Area area;
  double mean_people_in_view = 0;
  int max_people_in_view = 0;
  /// Consecutive windows of `window_s` from the first frame, each with at least one frame;
  /// none when the area is zero.
  std::vector<DensityWindow> density;
  /// People with at least two points, who have a speed.
  std::size_t walkers = 0;
  /// Over the walkers, their preferred speeds.
  Spread walking_speed_mps;
};

/// 10 s: long enough to smooth one frame's count, short enough to show a crowd come and go.
inline constexpr double kDensityWindowS = 10.0;

CrowdSummary summarize(const sim::Recording& recording, double window_s = kDensityWindowS);

/// The p-th percentile (p in [0, 1]) of `values`, linear between neighbours; 0 when empty.
double percentile(std::vector<double> values, double p);

}  // namespace socnav::crowds
