#include "socnav/crowds/sim_preset.h"

#include <utility>

#include "socnav/core/text.h"

namespace socnav::crowds {
namespace {

/// One block of the preset: `name:` and its keys, indented by two spaces.
class Block {
 public:
  explicit Block(const std::string& name) : text_(name + ":\n") {}
  Block& number(const std::string& key, double v) { return line(key, exact_number(v)); }
  Block& integer(const std::string& key, long long v) { return line(key, std::to_string(v)); }
  Block& word(const std::string& key, const std::string& v) { return line(key, v); }
  /// `key:` and its own keys, one level further in.
  Block& map(const std::string& key, const std::vector<std::pair<std::string, std::string>>& entries) {
    text_ += "  " + key + ":\n";
    for (const auto& [k, v] : entries) text_ += "    " + k + ": " + v + "\n";
    return *this;
  }
  const std::string& text() const { return text_; }

 private:
  Block& line(const std::string& key, const std::string& value) {
    text_ += "  " + key + ": " + value + "\n";
    return *this;
  }
  std::string text_;
};

}  // namespace

std::string sim_preset_yaml(const sim::SimConfig& c, const std::vector<std::string>& header_lines) {
  std::string text;
  for (const std::string& line : header_lines) text += line.empty() ? "#\n" : "# " + line + "\n";
  const sim::SocialForceParams& f = c.social_force;
  const sim::PedestrianDynamics& d = c.dynamics;
  const sim::StaticObstacleForceParams& o = d.static_obstacles;
  const Block blocks[] = {
      Block("social_force")
          .number("lambda", f.lambda)
          .number("gamma", f.gamma)
          .number("n", f.n)
          .number("n_prime", f.n_prime)
          .number("neighbour_range_m", f.neighbour_range_m)
          .number("fov_deg", f.fov_deg)
          .word("dodge_right", f.dodge_right ? "true" : "false"),
      Block("dynamics")
          .number("k_soc", d.k_soc)
          .number("k_des", d.k_des)
          .number("k_obs", d.k_obs)
          .number("obstacle_sigma_m", d.obstacle.sigma_m)
          .number("obstacle_range_m", d.obstacle.range_m)
          .number("velocity_retention", d.velocity_retention)
          .number("max_turn_rate_dps", d.max_turn_rate_dps)
          .number("target_switch_radius_m", d.target_switch_radius_m)
          .map("contact",
               {{"enabled", d.contact.enabled ? "true" : "false"}, {"sweeps", std::to_string(d.contact.sweeps)}}),
      Block("obstacles")
          .number("k", o.k)
          .number("sigma_m", o.sigma_m)
          .number("range_m", o.range_m)
          .number("k_tangential", o.k_tangential)
          .number("keep_right", o.keep_right),
      Block("groups")
          .number("k_coherence", c.groups.k_coherence)
          .number("k_repulsion", c.groups.k_repulsion)
          .number("ramp_m", c.groups.ramp_m),
      Block("timing").number("control_dt_s", c.control_dt_s).integer("substeps", c.substeps),
  };
  for (const Block& b : blocks) text += "\n" + b.text();
  Block episode("episode");
  episode.number("goal_radius_m", c.episode.goal_radius_m)
      .word("on_collision", c.episode.on_collision == sim::CollisionPolicy::EndEpisode ? "end" : "count");
  // optional, and left out at its default as paper.yaml leaves it
  if (c.episode.max_recorded_agent_steps != sim::EpisodeRules{}.max_recorded_agent_steps) {
    episode.integer("max_recorded_agent_steps", c.episode.max_recorded_agent_steps);
  }
  return text + "\n" + episode.text();
}

}  // namespace socnav::crowds
