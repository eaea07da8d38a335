#include "socnav/crowds/prediction.h"

#include <cassert>

namespace socnav::crowds {

using sim::Recording;
using sim::TrackPoint;

std::vector<TrackWindow> full_windows(const Recording& r, const PredictionTest& test) {
  std::vector<TrackWindow> windows;
  const std::size_t frames = static_cast<std::size_t>(test.frames());
  for (std::size_t p = 0; p < r.pedestrians.size(); ++p) {
    const std::vector<TrackPoint>& track = r.pedestrians[p].track;
    // run_start: the first point of the current run of consecutive frames
    std::size_t run_start = 0;
    for (std::size_t k = 0; k < track.size(); ++k) {
      if (k > 0 && track[k].frame - track[k - 1].frame != r.frame_step) run_start = k;
      if (k + 1 >= run_start + frames) windows.push_back({p, k + 1 - frames});
    }
  }
  return windows;
}

std::vector<Vec2> predict_constant_velocity(const Recording& r, const TrackWindow& window, const PredictionTest& test) {
  const std::vector<TrackPoint>& track = r.pedestrians[window.pedestrian].track;
  const std::size_t last = window.first + static_cast<std::size_t>(test.observed_frames) - 1;
  const Vec2 step_m = track[last].position_m - track[last - 1].position_m;
  std::vector<Vec2> predicted_m;
  for (int k = 1; k <= test.predicted_frames; ++k) predicted_m.push_back(track[last].position_m + k * step_m);
  return predicted_m;
}

PredictionScore score_predictor(const Recording& r, const Predictor& predictor, const PredictionTest& test) {
  PredictionScore score;
  for (const TrackWindow& w : full_windows(r, test)) {
    const std::vector<Vec2> predicted_m = predictor(r, w, test);
    assert(predicted_m.size() == static_cast<std::size_t>(test.predicted_frames));
    const TrackPoint* truth = &r.pedestrians[w.pedestrian].track[w.first + test.observed_frames];
    double sum_m = 0, error_m = 0;
    for (int k = 0; k < test.predicted_frames; ++k) {
      error_m = (predicted_m[k] - truth[k].position_m).norm();
      sum_m += error_m;
    }
    score.ade_m += sum_m / test.predicted_frames;
    score.fde_m += error_m;
    ++score.windows;
  }
  if (score.windows > 0) {
    score.ade_m /= static_cast<double>(score.windows);
    score.fde_m /= static_cast<double>(score.windows);
  }
  return score;
}

}  // namespace socnav::crowds
