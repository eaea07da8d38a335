#include "socnav/crowds/social_force_predictor.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>

#include "socnav/sim/pedestrian_step.h"

namespace socnav::crowds {

using sim::Recording;
using sim::RecordedPerson;
using sim::TrackPoint;
using sim::kFramePeriodS;
namespace {

/// Where a recorded person is at `t_s`, moving at the velocity of the annotated piece
/// around it; nothing when they are not annotated then.
std::optional<sim::Body> recorded_body(const RecordedPerson& p, long frame_step, double t_s) {
  const std::vector<TrackPoint>& track = p.track;
  if (track.size() < 2 || t_s < p.start_s() || t_s > p.end_s()) return std::nullopt;
  // the piece [k - 1, k] holding t_s; the last piece holds the track's end
  const auto later =
      std::upper_bound(track.begin(), track.end(), t_s, [](double t, const TrackPoint& q) { return t < q.t_s; });
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(later - track.begin()), track.size() - 1);
  const TrackPoint& a = track[k - 1];
  const TrackPoint& b = track[k];
  if (b.frame - a.frame != frame_step) return std::nullopt;
  const Vec2 velocity_mps = (b.position_m - a.position_m) / (b.t_s - a.t_s);
  const Vec2 position_m = a.position_m + (t_s - a.t_s) * velocity_mps;
  return sim::Body(position_m, velocity_mps, std::atan2(velocity_mps.y(), velocity_mps.x()));
}

/// The predicted person at the last observed frame: its velocity, a goal straight ahead
/// and the observed frames' mean speed as the preferred speed.
sim::AgentState observed_walker(const std::vector<TrackPoint>& track, std::size_t first, std::size_t last) {
  double observed_path_m = 0;
  for (std::size_t k = first + 1; k <= last; ++k) {
    observed_path_m += (track[k].position_m - track[k - 1].position_m).norm();
  }
  sim::AgentState a;
  a.position = track[last].position_m;
  a.velocity = (track[last].position_m - track[last - 1].position_m) / (track[last].t_s - track[last - 1].t_s);
  a.heading = std::atan2(a.velocity.y(), a.velocity.x());
  a.start = a.position;
  a.goal = a.position + kExtrapolatedGoalM * unit_or_zero(a.velocity);
  a.preferred_speed_mps = observed_path_m / (track[last].t_s - track[first].t_s);
  return a;
}

/// The others who are annotated at some time of the prediction.
std::vector<const RecordedPerson*> others_during(const Recording& r, std::size_t self, double from_s, double to_s) {
  std::vector<const RecordedPerson*> others;
  for (std::size_t p = 0; p < r.pedestrians.size(); ++p) {
    const RecordedPerson& other = r.pedestrians[p];
    if (p != self && other.start_s() <= to_s && other.end_s() >= from_s) others.push_back(&other);
  }
  return others;
}

}  // namespace

Predictor social_force_predictor(const sim::SimConfig& sim) {
  const sim::SocialForceModel model(sim.social_force);
  // whole integration steps per annotated frame (4 of 0.1 s)
  const int steps_per_frame = std::max(1, static_cast<int>(std::lround(kFramePeriodS / sim.integration_dt_s())));
  const double step_s = kFramePeriodS / steps_per_frame;
  const sim::PedestrianDynamics dynamics = sim.dynamics;
  return [model, steps_per_frame, step_s, dynamics](const Recording& r, const TrackWindow& window,
                                                    const PredictionTest& test) {
    const std::vector<TrackPoint>& track = r.pedestrians[window.pedestrian].track;
    const std::size_t last = window.first + static_cast<std::size_t>(test.observed_frames) - 1;
    sim::AgentState walker = observed_walker(track, window.first, last);
    Vec2 facing = unit_from_angle(walker.heading);
    const double t0_s = track[last].t_s;
    const std::vector<const RecordedPerson*> others =
        others_during(r, window.pedestrian, t0_s, t0_s + test.predicted_frames * kFramePeriodS);

    std::vector<Vec2> predicted_m;
    std::vector<sim::Body> neighbours;
    for (int step = 0; step < test.predicted_frames * steps_per_frame; ++step) {
      // the others where the recording has them at the start of the step
      neighbours.clear();
      for (const RecordedPerson* other : others) {
        if (const std::optional<sim::Body> body = recorded_body(*other, r.frame_step, t0_s + step * step_s)) {
          neighbours.push_back(*body);
        }
      }
      sim::step_pedestrian(walker, facing, neighbours, model, dynamics, step_s);
      if ((step + 1) % steps_per_frame == 0) predicted_m.push_back(walker.position);
    }
    assert(predicted_m.size() == static_cast<std::size_t>(test.predicted_frames));
    return predicted_m;
  };
}

}  // namespace socnav::crowds
