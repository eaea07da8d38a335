#include "socnav/sim/episode.h"

namespace socnav::sim {

EpisodeSummary summarise(const WorldState& s) {
  return {s.outcome, s.collisions, s.done() ? s.travel_time_s : s.t_s, s.min_dist_m, s.step};
}

EpisodeSummary run_episode(World& world, std::uint64_t seed, const Controller& controller, Trajectory* trajectory) {
  const WorldState* s = &world.reset(seed);
  if (trajectory) {
    *trajectory = Trajectory{};
    trajectory->scenario = world.spec().scenario.name;
    trajectory->seed = seed;
    trajectory->dt_s = world.spec().sim.control_dt_s;
    trajectory->platform = world.spec().platform.name;
    trajectory->walls = world.spec().scenario.walls;
    trajectory->t_s.push_back(s->t_s);
    trajectory->frames.push_back(s->agents);
  }
  while (!s->done()) {
    s = &world.step(controller(world));
    if (trajectory) {
      trajectory->t_s.push_back(s->t_s);
      trajectory->frames.push_back(s->agents);
    }
  }
  const EpisodeSummary summary = summarise(*s);
  if (trajectory) trajectory->summary = summary;
  return summary;
}

}  // namespace socnav::sim
