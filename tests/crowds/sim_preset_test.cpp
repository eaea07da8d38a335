#include "socnav/crowds/sim_preset.h"

#include <gtest/gtest.h>

#include "socnav/core/config.h"
#include "socnav/core/io.h"

namespace socnav::crowds {
namespace {

std::string differences(const std::string& a, const std::string& b) {
  const YamlDifference d = yaml_difference(a, b);
  return d.differs ? d.key + ": " + d.first + " against " + d.second : "";
}

TEST(SimPreset, PaperWrittenAgainHoldsPapersData) {
  const std::string paper = read_file(SOCNAV_CONFIGS_DIR "/sim/paper.yaml");
  const std::string written = sim_preset_yaml(sim::load_sim_config(SOCNAV_CONFIGS_DIR "/sim/paper.yaml"), {});
  EXPECT_EQ(differences(written, paper), "");
}

TEST(SimPreset, EveryKeyRoundTrips) {
  // every key at a value that is not its default, optional keys included
  const std::string text = R"(social_force: {lambda: 1.5, gamma: 0.25, n: 2.5, n_prime: 3.5, neighbour_range_m: 4,
                fov_deg: 120, dodge_right: false}
dynamics: {k_soc: 7.25, k_des: 1.125, k_obs: 0.5, obstacle_sigma_m: 0.7, obstacle_range_m: 1.5,
           velocity_retention: 0.875, max_turn_rate_dps: 90, target_switch_radius_m: 0.6,
           contact: {enabled: true, sweeps: 6}}
obstacles: {k: 5, sigma_m: 0.3, range_m: 0.9, k_tangential: 0.8, keep_right: 0.1}
groups: {k_coherence: 1.25, k_repulsion: 1.75, ramp_m: 0.4}
timing: {control_dt_s: 0.05, substeps: 2}
episode: {goal_radius_m: 0.4, on_collision: count, max_recorded_agent_steps: 1000}
)";
  const std::string written = sim_preset_yaml(sim::parse_sim_config(ConfigNode::parse(text, "every_key.yaml")), {});
  EXPECT_EQ(differences(written, text), "");
}

TEST(SimPreset, HeaderLinesAreComments) {
  const std::string written = sim_preset_yaml(sim::SimConfig{}, {"fitted by:", "", "  socnav crowds calibrate"});
  const std::string expected = "# fitted by:\n#\n#   socnav crowds calibrate\n\nsocial_force:\n";
  EXPECT_EQ(written.substr(0, expected.size()), expected);
}

}  // namespace
}  // namespace socnav::crowds
