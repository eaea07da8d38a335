#include "crowd_effect.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "socnav/core/error.h"

namespace socnav::eval {
namespace {

void check_counterpart(const sim::Trajectory& episode, const sim::Trajectory& without, std::size_t frames) {
  const std::string name =
      "scenario '" + episode.scenario + "' seed " + std::to_string(episode.seed) + ": the run without the robot ";
  if (without.scenario != episode.scenario || without.seed != episode.seed) {
    throw Error(name + "is of scenario '" + without.scenario + "' seed " + std::to_string(without.seed));
  }
  if (without.frames.size() < frames || without.t_s.size() < frames) {
    throw Error(name + "has " + std::to_string(without.frames.size()) + " frames, fewer than the episode's " +
                std::to_string(frames));
  }
  if (without.frames.front().size() != episode.frames.front().size()) {
    throw Error(name + "has " + std::to_string(without.frames.front().size()) + " agents, the episode " +
                std::to_string(episode.frames.front().size()));
  }
  for (std::size_t k = 0; k < frames; ++k) {
    if (std::abs(without.t_s[k] - episode.t_s[k]) > 1e-9) {
      throw Error(name + "has frame " + std::to_string(k) + " at another time (must be step for step the same)");
    }
  }
}

struct Deviation {
  double mean_m = 0.0, max_m = 0.0;
};

bool on_stage(const sim::Trajectory& t, std::size_t k, std::size_t i) { return !sim::offstage(t.frames[k][i]); }

// pedestrian i's distance from itself in the other run, at the frames where it is in the
// scene in both (a recorded person enters and may leave); nothing when there are none
std::optional<Deviation> deviation(const sim::Trajectory& a, const sim::Trajectory& b, std::size_t frames,
                                   std::size_t i) {
  Deviation d;
  int shared = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    if (!on_stage(a, k, i) || !on_stage(b, k, i)) continue;
    const double gap = (a.frames[k][i].position - b.frames[k][i].position).norm();
    d.mean_m += gap;
    d.max_m = std::max(d.max_m, gap);
    ++shared;
  }
  if (shared == 0) return std::nullopt;
  d.mean_m /= double(shared);
  return d;
}

// when pedestrian i reached its goal: the first frame where the simulator turned it back
// (its goal became its start) or, for a recorded person, moved it on to another waypoint
// or took it off the stage; else the end plus the rest of the way at its preferred speed.
// The goal counts from the frame where it came on stage.
double arrival_s(const sim::Trajectory& t, std::size_t frames, std::size_t i, double switch_radius_m) {
  std::size_t first = 0;
  while (first < frames && !on_stage(t, first, i)) ++first;
  const Vec2 goal = t.frames[first][i].goal;
  for (std::size_t k = first + 1; k < frames; ++k) {
    if (!on_stage(t, k, i) || t.frames[k][i].goal != goal) return t.t_s[k];
  }
  const sim::AgentState& last = t.frames[frames - 1][i];
  const double rest_m = std::max(0.0, (goal - last.position).norm() - switch_radius_m);
  return t.t_s[frames - 1] + rest_m / last.preferred_speed_mps;
}

// the work of pedestrian i's social force along its path, taken at each step's start frame
// as the simulator integrates it (a robot out of range adds nothing)
double social_work(const sim::Trajectory& t, std::size_t frames, std::size_t i, const sim::SocialForceModel& model,
                   double k_soc) {
  double work = 0.0;
  for (std::size_t k = 0; k + 1 < frames; ++k) {
    if (!on_stage(t, k, i) || !on_stage(t, k + 1, i)) continue;
    const std::vector<sim::AgentState>& f = t.frames[k];
    const sim::Body self(f[i].position, f[i].velocity, f[i].heading);
    Vec2 force = Vec2::Zero();
    for (std::size_t j = 0; j < f.size(); ++j) {
      if (j != i) force += model.pair_force(self, sim::Body(f[j].position, f[j].velocity, f[j].heading));
    }
    work += k_soc * std::abs(force.dot(t.frames[k + 1][i].position - f[i].position));
  }
  return work;
}

}  // namespace

void add_crowd_effect(const sim::Trajectory& episode, const sim::Trajectory& without, std::size_t frames,
                      const MetricsConfig& config, EpisodeMetrics& m) {
  check_counterpart(episode, without, frames);
  const std::size_t agents = episode.frames.front().size();
  if (agents < 2 || frames == 0) return;
  const sim::SocialForceModel model(config.social_force);
  double mean_sum = 0.0, max = 0.0, delay_sum = 0.0, work_sum = 0.0;
  int walkers = 0, present = 0;
  for (std::size_t i = 1; i < agents; ++i) {
    // a recorded person who never came on stage in both runs was not there to disturb
    const std::optional<Deviation> d = deviation(episode, without, frames, i);
    if (!d) continue;
    ++present;
    mean_sum += d->mean_m;
    max = std::max(max, d->max_m);
    work_sum +=
        social_work(episode, frames, i, model, config.k_soc) - social_work(without, frames, i, model, config.k_soc);
    // someone standing still has no way to go
    if (episode.frames.front()[i].preferred_speed_mps <= 0.0) continue;
    delay_sum += arrival_s(episode, frames, i, config.target_switch_radius_m) -
                 arrival_s(without, frames, i, config.target_switch_radius_m);
    ++walkers;
  }
  // a run without the robot that ended in a numerical error has nothing to compare
  if (!std::isfinite(mean_sum + max + work_sum + delay_sum) || present == 0) return;
  const double pedestrians = double(present);
  m.ped_deviation_mean_m = mean_sum / pedestrians;
  m.ped_deviation_max_m = max;
  m.ped_extra_work_jpkg = work_sum / pedestrians;
  if (walkers > 0) m.ped_delay_s = delay_sum / walkers;
}

}  // namespace socnav::eval
