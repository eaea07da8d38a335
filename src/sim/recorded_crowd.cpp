#include "recorded_crowd.h"

#include <algorithm>
#include <cmath>

namespace socnav::sim {
namespace {

// draws of the window's start before one that keeps the robot's start clear is given up
constexpr int kWindowDraws = 32;
// a person this much closer than touching to the robot's start makes the draw start again
constexpr double kStartClearanceM = 0.3;
// slower than this a recorded piece has no direction to face
constexpr double kStandingMps = 0.05;
// the episode's clock sums its steps (0.1 + 0.1 + ...): someone is still there at their last
// annotation's time, and already there at their first's, whichever side rounding lands
constexpr double kClockSlackS = 1e-9;

bool overlaps(const RecordedPerson& p, double from_s, double to_s) {
  return p.start_s() <= to_s && p.end_s() >= from_s;
}

// a person with a single annotation has no path to walk
bool walks(const RecordedPerson& p) { return p.track.size() >= 2; }

// the recorded piece that holds time t_s (clamped to the track)
std::size_t piece_at(const std::vector<TrackPoint>& track, double t_s) {
  const auto after =
      std::upper_bound(track.begin(), track.end(), t_s, [](double t, const TrackPoint& q) { return t < q.t_s; });
  return std::clamp<std::size_t>(std::size_t(after - track.begin()), 1, track.size() - 1);
}

struct RecordedMotion {
  Vec2 position_m, velocity_mps;
};

RecordedMotion motion_at(const RecordedPerson& p, double t_s) {
  const std::size_t k = piece_at(p.track, t_s);
  const TrackPoint& a = p.track[k - 1];
  const TrackPoint& b = p.track[k];
  const double span_s = b.t_s - a.t_s;
  const double f = std::clamp((t_s - a.t_s) / span_s, 0.0, 1.0);
  return {a.position_m + f * (b.position_m - a.position_m), (b.position_m - a.position_m) / span_s};
}

// points of the track after t_s, one every `spacing_m` of path, and its end
std::vector<Vec2> waypoints_after(const RecordedPerson& p, double t_s, const Vec2& from, double spacing_m) {
  std::vector<Vec2> out;
  Vec2 last = from;
  double walked_m = 0.0;
  for (const TrackPoint& q : p.track) {
    if (q.t_s <= t_s) continue;
    walked_m += (q.position_m - last).norm();
    last = q.position_m;
    if (walked_m >= spacing_m) {
      out.push_back(q.position_m);
      walked_m = 0.0;
    }
  }
  if (out.empty() || out.back() != p.track.back().position_m) out.push_back(p.track.back().position_m);
  return out;
}

void park(AgentState& a, std::size_t index) {
  a.position = offstage_position(index);
  a.velocity = Vec2::Zero();
}

}  // namespace

RecordedCrowd::RecordedCrowd(const RecordedCrowdSpec& spec, double window_s, std::size_t first_agent)
    : spec_(spec), window_s_(window_s), first_agent_(first_agent) {
  // the count of people in the window only rises where the window's end reaches someone's
  // first annotation, so its most lies at the earliest start or at one of those
  const std::vector<RecordedPerson>& people = spec_.people->pedestrians;
  auto count_at = [&](double start_s) {
    return std::size_t(std::count_if(people.begin(), people.end(), [&](const RecordedPerson& p) {
      return walks(p) && overlaps(p, start_s, start_s + window_s_);
    }));
  };
  slot_count_ = count_at(spec_.window_start_s.lo);
  for (const RecordedPerson& p : people) {
    const double start_s = p.start_s() - window_s_;
    if (start_s >= spec_.window_start_s.lo && start_s <= spec_.window_start_s.hi) {
      slot_count_ = std::max(slot_count_, count_at(start_s));
    }
  }
  slots_.resize(slot_count_);
}

void RecordedCrowd::assign_people() {
  std::size_t next = 0;
  for (const RecordedPerson& p : spec_.people->pedestrians) {
    if (walks(p) && overlaps(p, window_start_s_, window_start_s_ + window_s_)) {
      slots_[next++] = Slot{&p, Stage::Waiting, {}, 0};
    }
  }
  for (; next < slots_.size(); ++next) slots_[next] = Slot{};
}

void RecordedCrowd::reset(Rng& rng, const AgentState& robot, std::vector<AgentState>& agents) {
  for (int draw = 0; draw < kWindowDraws; ++draw) {
    window_start_s_ = rng.uniform(spec_.window_start_s.lo, spec_.window_start_s.hi);
    bool clear = true;
    for (const RecordedPerson& p : spec_.people->pedestrians) {
      if (!walks(p) || !overlaps(p, window_start_s_, window_start_s_)) continue;
      const double gap_m =
          (motion_at(p, window_start_s_).position_m - robot.position).norm() - robot.radius_m - spec_.radius_m;
      clear = clear && gap_m >= kStartClearanceM;
    }
    if (clear) break;
  }
  assign_people();
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const std::size_t index = first_agent_ + s;
    AgentState& a = agents[index];
    a = AgentState{};
    a.id = int(index);
    a.kind = AgentKind::Pedestrian;
    a.radius_m = spec_.radius_m;
    park(a, index);
    Slot& slot = slots_[s];
    if (!slot.person) continue;
    a.preferred_speed_mps = slot.person->preferred_speed_mps;
    a.start = slot.person->track.front().position_m;
    a.goal = slot.person->track.back().position_m;
    if (slot.person->start_s() <= window_start_s_) enter(slot, index, window_start_s_, agents);
  }
}

bool RecordedCrowd::force_driven(std::size_t index) const {
  if (!recorded(index)) return true;
  return spec_.mode == CrowdMode::Reactive && slots_[index - first_agent_].stage == Stage::OnStage;
}

void RecordedCrowd::enter(Slot& slot, std::size_t index, double recording_s, std::vector<AgentState>& agents) const {
  const RecordedMotion m = motion_at(*slot.person, recording_s);
  AgentState& a = agents[index];
  a.position = m.position_m;
  a.velocity = m.velocity_mps;
  const Vec2 ahead = m.velocity_mps.norm() > kStandingMps ? m.velocity_mps : Vec2(a.goal - a.position);
  a.heading = ahead.norm() > 0.0 ? std::atan2(ahead.y(), ahead.x()) : 0.0;
  slot.stage = Stage::OnStage;
  if (spec_.mode == CrowdMode::Reactive) {
    slot.waypoints = waypoints_after(*slot.person, recording_s, a.position, spec_.waypoint_spacing_m);
    slot.next_waypoint = 0;
    a.goal = slot.waypoints.front();
  }
}

void RecordedCrowd::advance(double t_s, double switch_radius_m, std::vector<AgentState>& agents,
                            std::vector<Body>& bodies) {
  const double recording_s = window_start_s_ + t_s;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    advance_slot(slots_[s], first_agent_ + s, recording_s, switch_radius_m, agents, bodies);
  }
}

void RecordedCrowd::advance_slot(Slot& slot, std::size_t index, double recording_s, double switch_radius_m,
                                 std::vector<AgentState>& agents, std::vector<Body>& bodies) const {
  AgentState& a = agents[index];
  Body& body = bodies[index];
  const auto moved_with_body = [&] {
    body.position = a.position;
    body.facing = unit_from_angle(a.heading);
  };
  if (slot.stage == Stage::Waiting && slot.person->start_s() <= recording_s + kClockSlackS) {
    enter(slot, index, recording_s, agents);
    moved_with_body();
    return;
  }
  if (slot.stage != Stage::OnStage) return;
  if (spec_.mode == CrowdMode::Replay) {
    if (recording_s > slot.person->end_s() + kClockSlackS) {
      slot.stage = Stage::Left;
      park(a, index);
      moved_with_body();
      return;
    }
    const RecordedMotion m = motion_at(*slot.person, recording_s);
    a.position = m.position_m;
    a.velocity = m.velocity_mps;
    if (a.velocity.norm() > kStandingMps) a.heading = std::atan2(a.velocity.y(), a.velocity.x());
    body.facing = unit_from_angle(a.heading);
    return;
  }
  // reactive: on to the next waypoint, and out at the last
  while ((slot.waypoints[slot.next_waypoint] - a.position).norm() < switch_radius_m) {
    if (slot.next_waypoint + 1 == slot.waypoints.size()) {
      slot.stage = Stage::Left;
      park(a, index);
      moved_with_body();
      return;
    }
    a.goal = slot.waypoints[++slot.next_waypoint];
  }
}

}  // namespace socnav::sim
