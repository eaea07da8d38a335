#pragma once
/// @file
/// What a policy sees, built in one place for collection, closed-loop rollouts and
/// deployment, so that it sees the same thing in training, in evaluation and on the
/// robot: an agent's depth frame exactly as the data set stores it (float32 metres, row 0
/// at the top, 0 = no return) and the desired force, the unit vector toward its target
/// in its own frame (x forward, y left), both from the same world state.

#include <array>
#include <cstdint>
#include <vector>

#include "socnav/core/rng.h"
#include "socnav/sensors/camera.h"
#include "socnav/sim/world.h"

namespace socnav::sensors {

struct Observation {
  std::vector<float> depth;  ///< width * height, row-major
  std::array<float, 2> desired_force{};
};

/// The desired force of `agent` in its own frame, as stored in the data set.
std::array<float, 2> desired_force_in_frame(const sim::AgentState& agent);

/// One per thread: it owns a camera and a scene.
class ObservationBuilder {
 public:
  explicit ObservationBuilder(const SensorConfig& config);

  /// Takes the world's current bodies into the scene; call once per step, before `observe`.
  void update(const sim::World& world);

  /// Agent `index`'s observation (0 is the robot, whose camera sits at the platform's
  /// mount; pedestrians' at the sensor config's). With depth noise enabled, `noise` draws
  /// it; `rgb`, when given, receives the colour image of the same camera.
  void observe(const sim::World& world, std::size_t index, Observation& out, Rng* noise = nullptr,
               std::vector<std::uint8_t>* rgb = nullptr);

  const SensorConfig& config() const { return config_; }
  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }

 private:
  SensorConfig config_;
  DepthCamera camera_;
  Scene scene_;
};

}  // namespace socnav::sensors
