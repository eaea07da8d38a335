#pragma once
/// @file
/// A recording of real pedestrians (ETH/UCY text form): each person's track in time and
/// space, as `socnav crowds`, the prediction test and the real-crowd scenarios read it.

#include <istream>
#include <string>
#include <vector>

#include "socnav/core/geometry.h"

namespace socnav::sim {

/// ETH and UCY annotate every 0.4 s (2.5 Hz), whatever the video's frame rate.
inline constexpr double kFramePeriodS = 0.4;

/// One annotated position of one person.
struct TrackPoint {
  long frame = 0;  ///< the file's frame number
  double t_s = 0;  ///< seconds since the recording's first frame
  Vec2 position_m = Vec2::Zero();
};

/// One person's rows, in frame order; frames where they were not annotated are missing.
struct RecordedPerson {
  long id = 0;
  std::vector<TrackPoint> track;  ///< at least one point
  double path_m = 0;              ///< summed straight pieces between consecutive points
  /// Median of the speeds over the pieces between consecutive points; 0 for a single point.
  double preferred_speed_mps = 0;

  double start_s() const { return track.front().t_s; }
  double end_s() const { return track.back().t_s; }
};

struct Recording {
  std::string source;  ///< file name, for messages
  /// Frame numbers between two annotations: the most common gap between one person's
  /// consecutive frames (6 in biwi_eth, 10 in the others), since the files do not say.
  long frame_step = 1;
  std::vector<long> frames;                 ///< the distinct frame numbers, ascending
  std::vector<RecordedPerson> pedestrians;  ///< by id, ascending
  /// People annotated in each of `frames`, same order.
  std::vector<int> people_per_frame;

  /// Seconds from the first frame to the last.
  double duration_s() const;
};

/// Reads rows `frame id x_m y_m [more columns]`, tab or space separated; frame and id must
/// be whole numbers (students001 writes them as 0.0, 1.0). Throws socnav::Error naming
/// `source` and the line for a non-numeric, short, non-finite or duplicate (frame, id) row,
/// and for a recording where no person appears in two frames (no frame step to derive).
Recording parse_recording(std::istream& in, const std::string& source);

/// parse_recording of the file at `path`; a missing or unreadable file is a socnav::Error.
Recording load_recording(const std::string& path);

/// `recording` with every position rotated by `rotate_rad` about the origin, then shifted
/// by `translate_m` (paths and speeds do not change).
Recording transformed(Recording recording, double rotate_rad, const Vec2& translate_m);

}  // namespace socnav::sim
