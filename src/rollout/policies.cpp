#include <cmath>
#include <filesystem>

#include "planners.h"
#include "socnav/rollout/generator_policy.h"
#include "socnav/core/error.h"
#include "socnav/core/text.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/learn/torchscript.h"
#include "socnav/rollout/policy.h"

namespace socnav::rollout {
namespace {

class ExpertPolicy : public Policy {
 public:
  std::string name() const override { return "expert"; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ExpertPolicy>(); }
  bool needs_observation() const override { return false; }
  Decision act(const sensors::Observation&, const sim::World& world) override {
    const sim::VelocityCommand c = expert_.command(world);
    const double top = world.spec().platform.max_speed_mps;
    return {{float(c.forward_mps / top), float(c.left_mps / top)}, 0.0f, c};
  }

 private:
  expert::SocialForceExpert expert_;
};

/// Full speed toward the goal, blind to people: the floor any policy must beat.
class StraightPolicy : public Policy {
 public:
  std::string name() const override { return "straight"; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<StraightPolicy>(); }
  bool needs_observation() const override { return false; }
  Decision act(const sensors::Observation& observation, const sim::World& world) override {
    return {observation.desired_force, 0.0f, to_command(observation.desired_force, world.spec().platform)};
  }
};

}  // namespace

void Policy::begin_slot(std::size_t, std::uint64_t episode_seed) { begin_episode(episode_seed); }

void Policy::act_batch(const std::vector<std::size_t>& slots, const std::vector<const sensors::Observation*>& observations,
                       const std::vector<const sim::World*>& worlds, std::vector<Decision>& out) {
  out.resize(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) out[i] = act(*observations[i], *worlds[i]);
}

Action executed_action(const Action& action) {
  const double x = action[0], y = action[1], norm = std::hypot(x, y);
  if (!std::isfinite(norm)) return {0.0f, 0.0f};
  if (norm <= 1.0) return action;
  return {float(x / norm), float(y / norm)};
}

sim::VelocityCommand to_command(const Action& action, const sim::PlatformSpec& platform) {
  const Action a = executed_action(action);
  return {double(a[0]) * platform.max_speed_mps, double(a[1]) * platform.max_speed_mps};
}

const std::vector<std::string>& builtin_policy_names() {
  static const std::vector<std::string> names{"expert", "straight", "untrained", "orca", "dwa"};
  return names;
}

std::unique_ptr<Policy> make_policy(const std::string& spec, const PolicyOptions& options) {
  if (spec == "expert") return std::make_unique<ExpertPolicy>();
  if (spec == "straight") return std::make_unique<StraightPolicy>();
  if (spec == "untrained") return make_untrained_generator(options);
  if (spec == "orca" || spec == "dwa") {
    if (options.configs_dir.empty()) throw Error("--policy " + spec + ": no configs folder to read baselines/ from");
    const std::string config = options.configs_dir + "/baselines/" + spec + ".yaml";
    const CameraView camera{options.camera_hfov_deg, options.camera_far_m};
    return spec == "orca" ? make_orca_policy(config, camera) : make_dwa_policy(config, camera);
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(spec, ec)) {
    // a ZIP archive: a TorchScript policy with its contract (or refused, naming why)
    if (learn::is_zip_archive(spec)) return make_torchscript_policy(spec, options);
    return make_generator_policy(spec, options);
  }
  // a path that is not there says so first; a name near a known one, which it meant
  if (spec.find('/') != std::string::npos || std::filesystem::path(spec).extension() == ".pt") {
    throw Error("--policy " + spec + ": no such file" +
                (std::filesystem::exists(spec, ec) ? " (it is a folder; give a checkpoint, e.g. runs/bc/best.pt)" : ""));
  }
  if (const std::string known = nearest_word(spec, builtin_policy_names()); !known.empty()) {
    throw Error("--policy " + spec + ": no such policy (did you mean " + known + "?)");
  }
  std::string names;
  for (const std::string& n : builtin_policy_names()) names += (names.empty() ? "" : ", ") + n;
  throw Error("--policy " + spec + ": neither a policy name (" + names +
              ") nor a checkpoint file (e.g. runs/bc/best.pt)");
}

}  // namespace socnav::rollout
