#pragma once
/// @file
/// The trajectory-prediction test of ETH/UCY work: observe a person for 8 frames (3.2 s),
/// predict the next 12 (4.8 s), score the mean displacement over the 12 (ADE) and the
/// displacement at the 12th (FDE), in metres.

#include <cstddef>
#include <functional>
#include <vector>

#include "socnav/sim/recording.h"

namespace socnav::crowds {

struct PredictionTest {
  int observed_frames = 8;    ///< 3.2 s at 0.4 s a frame
  int predicted_frames = 12;  ///< 4.8 s
  int frames() const { return observed_frames + predicted_frames; }
};

/// One person's stretch of `PredictionTest::frames()` consecutive frames (no frame skipped):
/// `track[first]` to `track[first + frames() - 1]` of `recording.pedestrians[pedestrian]`.
struct TrackWindow {
  std::size_t pedestrian = 0;
  std::size_t first = 0;
};

/// Every window of every person, sliding by one frame, as the field's benchmark counts them.
std::vector<TrackWindow> full_windows(const sim::Recording& recording, const PredictionTest& test);

/// A predictor sees the whole recording (a crowd model needs the others) but must use only
/// the predicted person's observed frames (the social-force predictor also reads the
/// others' recorded future, and says so); it returns `test.predicted_frames` positions,
/// one frame apart.
using Predictor = std::function<std::vector<Vec2>(const sim::Recording&, const TrackWindow&, const PredictionTest&)>;

/// Walks on at the last observed velocity (the last two observed positions).
std::vector<Vec2> predict_constant_velocity(const sim::Recording& recording, const TrackWindow& window,
                                            const PredictionTest& test);

struct PredictionScore {
  std::size_t windows = 0;
  double ade_m = 0;  ///< mean over the windows of the mean displacement over the predicted frames
  double fde_m = 0;  ///< mean over the windows of the displacement at the last predicted frame
};

/// `predictor` on every full window of `recording`; zero windows give zero errors. With
/// `threads` > 1 the windows are shared among that many threads (the predictor is called
/// from all of them at once), and the errors are summed in window order: the same score,
/// bit for bit, for every thread count.
PredictionScore score_predictor(const sim::Recording& recording, const Predictor& predictor,
                                const PredictionTest& test = {}, int threads = 1);

}  // namespace socnav::crowds
