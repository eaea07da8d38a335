#include "socnav/crowds/free_run.h"

#include <cmath>
#include <limits>
#include <memory>

#include "socnav/sim/world.h"

namespace socnav::crowds {
namespace {

std::vector<std::vector<sim::AgentState>> sampled_run(const sim::Recording& recording, const sim::SimConfig& sim,
                                                      double radius_m, sim::CrowdMode mode) {
  sim::WorldSpec spec;
  spec.sim = sim;
  sim::ScenarioSpec& s = spec.scenario;
  s.name = "free_run";
  s.timeout_s = recording.duration_s() + 1.0;
  s.timeout_reference_speed_mps = spec.platform.max_speed_mps;
  s.test_seeds = {1};
  // the robot stands offstage, its goal beyond it: nobody meets it and it never arrives
  const Vec2 away = sim::offstage_position(0);
  s.robot.start = {{away.x(), away.x()}, {away.y(), away.y()}, {0, 0}};
  s.robot.goal = {{away.x() + 100.0, away.x() + 100.0}, {away.y(), away.y()}};
  sim::RecordedCrowdSpec crowd;
  crowd.mode = mode;
  crowd.window_start_s = {0.0, 0.0};
  crowd.radius_m = radius_m;
  crowd.people = std::make_shared<const sim::Recording>(recording);
  s.crowd = crowd;
  sim::World world(spec);
  const int steps_per_frame = std::max(1, int(std::lround(sim::kFramePeriodS / sim.control_dt_s)));
  std::vector<std::vector<sim::AgentState>> frames{world.reset(1).agents};
  for (int k = 1; !world.state().done(); ++k) {
    const sim::WorldState& state = world.step(sim::VelocityCommand{});
    if (k % steps_per_frame == 0) frames.push_back(state.agents);
  }
  return frames;
}

}  // namespace

CrowdShape shape_of(const std::vector<std::vector<sim::AgentState>>& frames, double radius_m) {
  std::vector<double> speeds, nearest;
  std::size_t near_contacts = 0;
  CrowdShape shape;
  for (const std::vector<sim::AgentState>& frame : frames) {
    for (std::size_t i = 1; i < frame.size(); ++i) {
      if (sim::offstage(frame[i])) continue;
      ++shape.person_frames;
      speeds.push_back(frame[i].velocity.norm());
      double closest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 1; j < frame.size(); ++j) {
        if (j != i && !sim::offstage(frame[j]))
          closest = std::min(closest, (frame[j].position - frame[i].position).norm());
      }
      if (!std::isfinite(closest)) continue;
      nearest.push_back(closest);
      near_contacts += closest - 2.0 * radius_m < kNearContactM;
    }
  }
  shape.speed_mps = {percentile(speeds, 0.1), percentile(speeds, 0.5), percentile(speeds, 0.9)};
  shape.nearest_m = {percentile(nearest, 0.1), percentile(nearest, 0.5), percentile(nearest, 0.9)};
  shape.near_contact_rate = nearest.empty() ? 0.0 : double(near_contacts) / double(nearest.size());
  return shape;
}

FreeRun free_run(const sim::Recording& recording, const sim::SimConfig& sim, double radius_m) {
  return {shape_of(sampled_run(recording, sim, radius_m, sim::CrowdMode::Replay), radius_m),
          shape_of(sampled_run(recording, sim, radius_m, sim::CrowdMode::Reactive), radius_m)};
}

}  // namespace socnav::crowds
