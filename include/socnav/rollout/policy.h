#pragma once
/// @file
/// Policies that drive the robot in closed loop, one interface for learned and hand-made
/// ones: a generator checkpoint (deterministic: the Gaussian mean; stochastic: a seeded
/// draw with the learned standard deviation), an untrained generator (seeded), the
/// social-force expert, and `straight` (full speed toward the goal, ignoring people) as a
/// floor. No LibTorch in this header.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "socnav/sensors/observation.h"
#include "socnav/sim/world.h"

namespace socnav::rollout {

/// The commanded velocity in the robot's frame (x forward, y left) divided by the
/// platform's top speed: the data set's `action`.
using Action = std::array<float, 2>;

struct Decision {
  Action action{};
  /// log density of `action` under the policy (0 for deterministic policies).
  float log_prob = 0.0f;
  /// What the robot is commanded, m/s: `to_command(action)` for learned policies; the
  /// expert's own command, unrounded, so that it drives exactly as in `simulate`.
  sim::VelocityCommand command;
};

class Policy {
 public:
  virtual ~Policy() = default;
  /// Short name for tables and file names ("expert", "straight", "bc").
  virtual std::string name() const = 0;
  /// An independent copy for another worker thread.
  virtual std::unique_ptr<Policy> clone() const = 0;
  /// Called on each worker thread before its first decision (learned policies set
  /// LibTorch's threads there: each thread has its own OpenMP setting).
  virtual void prepare_thread() {}
  /// Called before each episode: stochastic policies reseed from it, so an episode's
  /// draws do not depend on which worker ran it.
  virtual void begin_episode(std::uint64_t /*episode_seed*/) {}
  /// False when `act` ignores the observation (no frame is rendered then).
  virtual bool needs_observation() const { return true; }
  /// Input size a learned policy was built for (0: any).
  virtual int input_width() const { return 0; }
  virtual int input_height() const { return 0; }
  virtual Decision act(const sensors::Observation& observation, const sim::World& world) = 0;

  /// The batched closed loop: the engine advances a block of episodes in lockstep, each
  /// in a slot of its own. `begin_slot` starts slot `slot`'s episode (as begin_episode
  /// does the single one); `act_batch` decides for the episodes of `slots` at once,
  /// observations[i] and worlds[i] being slot slots[i]'s, into `out` (resized to fit).
  /// Learned policies decide in one forward pass. The defaults call begin_episode and act
  /// one by one, which is right for policies that keep nothing between an episode's steps
  /// (the expert, straight).
  virtual void begin_slot(std::size_t slot, std::uint64_t episode_seed);
  /// True when act_batch decides a block at once; the engine advances other policies'
  /// episodes one at a time (a block would only spread their worlds over more memory).
  virtual bool batches() const { return false; }
  virtual void act_batch(const std::vector<std::size_t>& slots,
                         const std::vector<const sensors::Observation*>& observations,
                         const std::vector<const sim::World*>& worlds, std::vector<Decision>& out);
  /// The image features of frame `i` of the last act_batch (a generator's trunk output),
  /// for a caller that would compute them again; empty for policies that keep none.
  virtual std::vector<float> image_features(std::size_t /*i*/) const { return {}; }
};

/// What the robot executes of `action`: the action itself within the unit disc (the
/// platform's top speed, where every expert label lies), scaled back onto its edge beyond
/// it; zero when not finite. A stochastic policy's draw can leave the disc; the robot,
/// the critic and every metric see this instead (the draw stays for its log-probability).
Action executed_action(const Action& action);

/// The velocity command that `action` asks of the world's robot: its executed part at
/// the platform's top speed.
sim::VelocityCommand to_command(const Action& action, const sim::PlatformSpec& platform);

struct PolicyOptions {
  /// Generator checkpoints: draw from the Gaussian (seeded per episode) instead of its mean.
  bool stochastic = false;
  /// Seed and input size of an untrained generator's weights (the camera's size).
  std::uint64_t untrained_seed = 1;
  int width_px = 80, height_px = 50;
  /// The camera's field of view and far limit: a model-based baseline sees the people in it.
  double camera_hfov_deg = 70.0, camera_far_m = 3.5;
  /// Where the baselines' parameters are (`<configs>/baselines/NAME.yaml`).
  std::string configs_dir;
};

/// The policies make_policy knows by name: expert, straight, untrained, orca, dwa.
const std::vector<std::string>& builtin_policy_names();

/// `expert`, `straight`, `untrained`, `orca` or `dwa` (configs/baselines/NAME.yaml), a generator
/// checkpoint or a TorchScript policy (`.pt`). Throws socnav::Error with one line for an
/// unknown name or a foreign, truncated or corrupt file.
std::unique_ptr<Policy> make_policy(const std::string& spec, const PolicyOptions& options = {});

}  // namespace socnav::rollout
