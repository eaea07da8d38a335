#pragma once
// Small imitation tasks that the GAIL tests share, seen in 16 x 10 depth frames: walk to a
// goal 4 m ahead on an open floor, or 5 m past a person standing beside the straight line;
// the expert's data set and a behavior-cloning start trained so briefly that it barely moves.

#include <filesystem>
#include <fstream>
#include <string>

#include "socnav/collect/collector.h"
#include "socnav/core/io.h"
#include "socnav/learn/behavior_cloning.h"

namespace socnav::testing {

/// Writes the task's configs into `root` (emptied first): sim/ and platforms/ as shipped,
/// sensors/small.yaml (16 x 10), scenarios/walk.yaml and scenarios/detour.yaml.
inline void write_small_walk(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  fs::remove_all(root);
  fs::create_directories(root / "sensors");
  fs::create_directories(root / "scenarios");
  for (const char* folder : {"sim", "platforms"}) {
    fs::copy(fs::path(SOCNAV_CONFIGS_DIR) / folder, root / folder, fs::copy_options::recursive);
  }
  std::string sensors = read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sensors/paper.yaml");
  sensors.replace(sensors.find("width_px: 80"), 12, "width_px: 16");
  sensors.replace(sensors.find("height_px: 50"), 13, "height_px: 10");
  std::ofstream(root / "sensors" / "small.yaml") << sensors;
  std::ofstream(root / "scenarios" / "walk.yaml") << R"yaml(name: walk
label: "(w)"
description: "walk to a goal 4 m ahead on an open floor"
timeout_s: 7
layout:
  walls:
    - [-9, -4, 9, -4]
    - [-9, 4, 9, 4]
robot:
  platform: sim_agent
  start: {x: [-2.2, -1.8], y: [-0.3, 0.3], heading_deg: [-30, 30]}
  goal: {x: 2.0, y: 0.0}
test_seeds: [11, 12, 13]
)yaml";
  // the person's goal is where it stands, at the slowest speed a scenario allows: it stays
  // put but for a nudge; the straight line passes it at 0.8 m (contact is at 0.55 m)
  std::ofstream(root / "scenarios" / "detour.yaml") << R"yaml(name: detour
label: "(d)"
description: "walk to a goal 5 m ahead past a person standing 0.8 m beside the straight line"
timeout_s: 9
layout:
  walls:
    - [-9, -4, 9, -4]
    - [-9, 4, 9, 4]
robot:
  platform: sim_agent
  start: {x: [-2.6, -2.4], y: [-0.1, 0.1], heading_deg: [-10, 10]}
  goal: {x: 2.5, y: 0.0}
pedestrians:
  - start: {x: 0.0, y: 0.8, heading_deg: 180}
    goal: {x: 0.0, y: 0.8}
    speed_mps: 0.05
test_seeds: [21, 22, 23]
)yaml";
}

/// Trains a behavior-cloning start at the small tasks' size into `bc_dir` from `data`, with
/// bc_quick's recipe but `epochs` at `learning_rate`.
inline void train_small_bc(const std::string& data, const std::string& bc_dir, int epochs, double learning_rate) {
  learn::BcConfig b = learn::parse_bc_config(read_file(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_quick.yaml"),
                                             "bc_quick.yaml");
  b.epochs = epochs;
  b.learning_rate = learning_rate;
  b.model.width_px = 16;
  b.model.height_px = 10;
  learn::train_bc(b, data, bc_dir);
}

/// Collects the expert's 600 pairs of `scenario` into `data`, with the configs of `root`.
inline void collect_small(const std::filesystem::path& root, const std::string& data, const std::string& scenario) {
  collect::CollectConfig c;
  c.scenarios = {scenario};
  c.sensor_config = "small";
  c.pairs = 600;
  c.eval_pairs = 100;
  c.pedestrian_perspectives = 0;
  c.source = "small " + scenario + " test task";
  collect::collect(c, sim::ConfigPaths{root.string()}, data);
}

/// Collects the walk's expert data into `data` and trains the weak BC start into `bc_dir`
/// (1 epoch at learning rate 1e-6).
inline void make_small_walk_start(const std::filesystem::path& root, const std::string& data,
                                  const std::string& bc_dir) {
  collect_small(root, data, "walk");
  train_small_bc(data, bc_dir, 1, 1e-6);
}

/// The two GAIL recipes at the small task's scale, the YAML of their policy, cost, critic,
/// value, anchor and TRPO maps (`trpo` holds the TRPO keys both share): "paper" (a
/// weight-clipped critic on the depth image, every layer trained by TRPO) and "socnav" (a
/// gradient-penalty critic and a value network on the BC trunk's features, only the
/// fully connected layers trained, the proximity and time costs, an anchor to the BC start (fading
/// fast: the start is deliberately weak) and an entropy term).
inline std::string small_gail_recipe(const std::string& recipe, const std::string& trpo) {
  if (recipe == "paper") {
    return "cost: {collision: 10, gamma: 0.99, lambda: 0.95}\n"
           "critic: {channels: 8, hidden: 32, learning_rate: 1.0e-3, batch_size: 64, steps: 4, warmup_iterations: 1, "
           "warmup_steps: 12, chunk_size: 16}\n"
           "value: {channels: 8, hidden: 32, epochs: 3, batch_size: 64, chunk_size: 16}\n"
           "trpo: {" + trpo + "}\n";
  }
  return "policy: {train: head, initial_std: 0.3}\n"
         "cost: {collision: 10, proximity_weight: 2.0, proximity_range_m: 1.2, time: 2.0, gamma: 0.99, lambda: 0.95}\n"
         "critic: {input: bc_features, lipschitz: gradient_penalty, optimizer: adam, hidden: 32, learning_rate: 1.0e-3, "
         "batch_size: 64, steps: 4, warmup_iterations: 1, warmup_steps: 12, chunk_size: 16}\n"
         "value: {input: bc_features, hidden: 32, epochs: 3, batch_size: 64, chunk_size: 16}\n"
         "anchor: {to: bc_start, weight: 1.0, decay: 0.5, lateral_share: 0.05, faster_free: true, batch_size: 128}\n"
         "trpo: {" + trpo + ", entropy_coefficient: 0.01}\n";
}

}  // namespace socnav::testing
