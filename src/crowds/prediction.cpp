#include "socnav/crowds/prediction.h"

#include <cassert>
#include <thread>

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

namespace {

struct WindowError {
  double ade_m = 0, fde_m = 0;
};

WindowError window_error(const Recording& r, const TrackWindow& w, const std::vector<Vec2>& predicted_m,
                         const PredictionTest& test) {
  assert(predicted_m.size() == static_cast<std::size_t>(test.predicted_frames));
  const TrackPoint* truth = &r.pedestrians[w.pedestrian].track[w.first + test.observed_frames];
  WindowError e;
  for (int k = 0; k < test.predicted_frames; ++k) {
    e.fde_m = (predicted_m[k] - truth[k].position_m).norm();
    e.ade_m += e.fde_m;
  }
  e.ade_m /= test.predicted_frames;
  return e;
}

}  // namespace

PredictionScore score_predictor(const Recording& r, const Predictor& predictor, const PredictionTest& test,
                                int threads) {
  assert(threads >= 1);
  const std::vector<TrackWindow> windows = full_windows(r, test);
  // each window's errors in its own slot, so that the sum's order does not depend on the threads
  std::vector<WindowError> errors(windows.size());
  const auto score_block = [&](std::size_t block) {
    for (std::size_t w = block; w < windows.size(); w += static_cast<std::size_t>(threads)) {
      errors[w] = window_error(r, windows[w], predictor(r, windows[w], test), test);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(score_block, static_cast<std::size_t>(t));
  score_block(0);
  for (std::thread& t : pool) t.join();

  PredictionScore score;
  score.windows = windows.size();
  for (const WindowError& e : errors) {
    score.ade_m += e.ade_m;
    score.fde_m += e.fde_m;
  }
  if (score.windows > 0) {
    score.ade_m /= static_cast<double>(score.windows);
    score.fde_m /= static_cast<double>(score.windows);
  }
  return score;
}

}  // namespace socnav::crowds
