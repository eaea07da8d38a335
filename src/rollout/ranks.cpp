#include "ranks.h"

#include "socnav/dist/bytes.h"

namespace socnav::rollout {
namespace {

void put(dist::ByteWriter& w, const Vec2& v) {
  w.put(v.x());
  w.put(v.y());
}
Vec2 get_vec2(dist::ByteReader& r) {
  const double x = r.get<double>();
  return {x, r.get<double>()};
}

void put(dist::ByteWriter& w, const sim::AgentState& a) {
  w.put(a.id);
  w.put(a.kind);
  put(w, a.position);
  put(w, a.velocity);
  w.put(a.heading);
  put(w, a.goal);
  put(w, a.start);
  w.put(a.radius_m);
  w.put(a.preferred_speed_mps);
  w.put(a.group);
}
sim::AgentState get_agent(dist::ByteReader& r) {
  sim::AgentState a;
  a.id = r.get<int>();
  a.kind = r.get<sim::AgentKind>();
  a.position = get_vec2(r);
  a.velocity = get_vec2(r);
  a.heading = r.get<double>();
  a.goal = get_vec2(r);
  a.start = get_vec2(r);
  a.radius_m = r.get<double>();
  a.preferred_speed_mps = r.get<double>();
  a.group = r.get<int>();
  return a;
}

void put(dist::ByteWriter& w, const sim::Trajectory& t) {
  w.put_string(t.scenario);
  w.put(t.seed);
  w.put(t.dt_s);
  w.put_string(t.platform);
  w.put<std::uint64_t>(t.walls.size());
  for (const Segment& s : t.walls) put(w, s.a), put(w, s.b);
  w.put<std::uint64_t>(t.obstacles.size());
  for (const sim::Obstacle& o : t.obstacles) {
    w.put(o.shape);
    put(w, o.centre), put(w, o.half_size_m);
    w.put(o.radius_m), w.put(o.yaw_rad), w.put(o.height_m);
  }
  w.put_vector(t.t_s);
  w.put<std::uint64_t>(t.frames.size());
  for (const auto& frame : t.frames) {
    w.put<std::uint64_t>(frame.size());
    for (const sim::AgentState& a : frame) put(w, a);
  }
  w.put_vector(t.actions);
  w.put_vector(t.expert_actions);
  w.put(t.summary);
}
sim::Trajectory get_trajectory(dist::ByteReader& r) {
  sim::Trajectory t;
  t.scenario = r.get_string();
  t.seed = r.get<std::uint64_t>();
  t.dt_s = r.get<double>();
  t.platform = r.get_string();
  t.walls.resize(r.get<std::uint64_t>());
  for (Segment& s : t.walls) s.a = get_vec2(r), s.b = get_vec2(r);
  t.obstacles.resize(r.get<std::uint64_t>());
  for (sim::Obstacle& o : t.obstacles) {
    o.shape = r.get<sim::ObstacleShape>();
    o.centre = get_vec2(r), o.half_size_m = get_vec2(r);
    o.radius_m = r.get<double>(), o.yaw_rad = r.get<double>(), o.height_m = r.get<double>();
  }
  t.t_s = r.get_vector<double>();
  t.frames.resize(r.get<std::uint64_t>());
  for (auto& frame : t.frames) {
    frame.resize(r.get<std::uint64_t>());
    for (sim::AgentState& a : frame) a = get_agent(r);
  }
  t.actions = r.get_vector<std::array<double, 2>>();
  t.expert_actions = r.get_vector<std::array<double, 2>>();
  t.summary = r.get<sim::EpisodeSummary>();
  return t;
}

}  // namespace

dist::Bytes pack_results(const std::vector<EpisodeResult>& results) {
  dist::ByteWriter w;
  w.put<std::uint64_t>(results.size());
  for (const EpisodeResult& e : results) {
    w.put(e.request.world);
    w.put(e.request.seed);
    put(w, e.trajectory);
    w.put<std::uint64_t>(e.steps.size());
    for (const StepRecord& s : e.steps) {
      w.put_vector(s.observation.depth);
      w.put(s.observation.desired_force);
      w.put(s.decision);
      w.put(s.min_dist_m);
      w.put(s.goal_distance_m);
      w.put(s.progress_m);
      w.put(s.done);
      w.put(s.collision);
      w.put(s.absorbing);
      w.put_vector(s.image_features);
    }
  }
  return w.take();
}

std::vector<EpisodeResult> unpack_results(const dist::Bytes& block) {
  dist::ByteReader r(block);
  std::vector<EpisodeResult> results(r.get<std::uint64_t>());
  for (EpisodeResult& e : results) {
    e.request.world = r.get<std::size_t>();
    e.request.seed = r.get<std::uint64_t>();
    e.trajectory = get_trajectory(r);
    e.steps.resize(r.get<std::uint64_t>());
    for (StepRecord& s : e.steps) {
      s.observation.depth = r.get_vector<float>();
      s.observation.desired_force = r.get<std::array<float, 2>>();
      s.decision = r.get<Decision>();
      s.min_dist_m = r.get<double>();
      s.goal_distance_m = r.get<double>();
      s.progress_m = r.get<double>();
      s.done = r.get<bool>();
      s.collision = r.get<bool>();
      s.absorbing = r.get<bool>();
      s.image_features = r.get_vector<float>();
    }
  }
  if (!r.done()) throw Error("internal error: a block of episode results from another rank has trailing bytes");
  return results;
}

}  // namespace socnav::rollout
