#include "socnav/sensors/observation.h"

#include <cassert>

namespace socnav::sensors {

std::array<float, 2> desired_force_in_frame(const sim::AgentState& agent) {
  const Vec2 f = world_to_body(unit_or_zero(agent.goal - agent.position), agent.heading);
  return {float(f.x()), float(f.y())};
}

ObservationBuilder::ObservationBuilder(const SensorConfig& config) : config_(config), camera_(config.camera) {}

void ObservationBuilder::update(const sim::World& world) {
  build_scene(world.spec(), world.state(), config_.style, scene_);
}

void ObservationBuilder::observe(const sim::World& world, std::size_t index, Observation& out, Rng* noise,
                                 std::vector<std::uint8_t>* rgb) {
  assert(index < world.state().agents.size());
  const sim::AgentState& agent = world.state().agents[index];
  const sim::CameraMount& mount = index == 0 ? world.spec().platform.camera : config_.pedestrian_mount;
  camera_.render(scene_, mounted_pose(agent, mount), out.depth, rgb, noise);
  out.desired_force = desired_force_in_frame(agent);
}

}  // namespace socnav::sensors
