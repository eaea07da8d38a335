// socnav crowds: real pedestrian recordings (ETH/UCY), what they show of their crowds.

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.h"
#include "socnav/crowds/free_run.h"
#include "socnav/crowds/prediction.h"
#include "socnav/crowds/social_force_predictor.h"
#include "socnav/crowds/statistics.h"
#include "socnav/sim/config.h"
#include "socnav/sim/recording.h"

namespace socnav::app {
namespace {

void print_density(const std::vector<crowds::DensityWindow>& windows) {
  if (windows.empty()) {
    std::cout << "density              none: the area is zero\n";
    return;
  }
  const auto by_density = [](const auto& a, const auto& b) { return a.people_per_m2 < b.people_per_m2; };
  const auto [lo, hi] = std::minmax_element(windows.begin(), windows.end(), by_density);
  double sum = 0;
  for (const crowds::DensityWindow& w : windows) sum += w.people_per_m2;
  std::cout << fmt::format(
      "density              people per m^2 of the area, over {} windows of {:g} s: min {:.4f}, mean {:.4f}, "
      "max {:.4f} (from {:g} s)\n",
      windows.size(), crowds::kDensityWindowS, lo->people_per_m2, sum / windows.size(), hi->people_per_m2, hi->start_s);
}

void print_info(const std::string& path) {
  const sim::Recording r = sim::load_recording(path);
  const crowds::CrowdSummary s = crowds::summarize(r);
  const crowds::Area& a = s.area;
  std::cout << fmt::format("{}\n", path);
  std::cout << fmt::format("frames               {} (frame numbers step by {}, {:g} s apart)\n", s.frames, r.frame_step,
                           sim::kFramePeriodS);
  std::cout << fmt::format("pedestrians          {}\n", s.pedestrians);
  std::cout << fmt::format("duration             {:.1f} s\n", s.duration_s);
  std::cout << fmt::format(
      "area                 {:.2f} m x {:.2f} m = {:.1f} m^2 (x {:.2f} to {:.2f}, y {:.2f} to {:.2f})\n", a.width_m(),
      a.height_m(), a.area_m2(), a.min_m.x(), a.max_m.x(), a.min_m.y(), a.max_m.y());
  std::cout << fmt::format("people in view       mean {:.1f} per frame, max {}\n", s.mean_people_in_view,
                           s.max_people_in_view);
  print_density(s.density);
  const crowds::Spread& v = s.walking_speed_mps;
  std::cout << fmt::format(
      "walking speed        median {:.2f} m/s, 10th percentile {:.2f}, 90th {:.2f} (each person's median, over "
      "the {} seen in two frames or more)\n",
      v.median, v.p10, v.p90, s.walkers);
}

void print_prediction(const std::string& path, const std::string& configs_dir, const std::string& sim_config) {
  const sim::Recording r = sim::load_recording(path);
  const sim::SimConfig model = sim::load_sim_config(sim::ConfigPaths{configs_dir}.sim(sim_config));
  const crowds::PredictionTest test;
  const crowds::PredictionScore cv = crowds::score_predictor(r, crowds::predict_constant_velocity, test);
  const crowds::PredictionScore sf = crowds::score_predictor(r, crowds::social_force_predictor(model), test);
  std::cout << fmt::format(
      "{}: observe {} frames ({:g} s), predict {} ({:g} s), over {} windows of {} consecutive frames\n", path,
      test.observed_frames, test.observed_frames * sim::kFramePeriodS, test.predicted_frames,
      test.predicted_frames * sim::kFramePeriodS, cv.windows, test.frames());
  std::cout << fmt::format("{:<20} {:>8} {:>8}\n", "predictor", "ADE (m)", "FDE (m)");
  std::cout << fmt::format("{:<20} {:>8.3f} {:>8.3f}\n", "constant velocity", cv.ade_m, cv.fde_m);
  std::cout << fmt::format("{:<20} {:>8.3f} {:>8.3f}\n", "social force", sf.ade_m, sf.fde_m);
}

std::string shape_row(const std::string& name, const crowds::CrowdShape& c) {
  return fmt::format("{:<24} {:>9} {:>5.2f} {:>5.2f} {:>5.2f} {:>6.2f} {:>5.2f} {:>5.2f} {:>8.3f}\n", name,
                     c.person_frames, c.speed_mps.p10, c.speed_mps.median, c.speed_mps.p90, c.nearest_m.p10,
                     c.nearest_m.median, c.nearest_m.p90, c.near_contact_rate);
}

void print_comparison(const std::string& path, const std::vector<std::string>& sim_configs, double radius_m,
                      const std::string& configs_dir) {
  const sim::Recording r = sim::load_recording(path);
  const sim::ConfigPaths paths{configs_dir};
  std::cout << fmt::format(
      "{}: every {:g} s of {:.0f} s, the recorded people replayed and the same people as socnav's pedestrians\n"
      "(from their recorded start toward their path's waypoints, no robot); bodies of {:g} m, near contact: a gap "
      "under {:g} m\n",
      path, sim::kFramePeriodS, r.duration_s(), radius_m, crowds::kNearContactM);
  std::cout << fmt::format("{:<24} {:>9} {:>17} {:>18} {:>8}\n", "", "person-", "speed (m/s)", "nearest (m)", "near");
  std::cout << fmt::format("{:<24} {:>9} {:>5} {:>5} {:>5} {:>6} {:>5} {:>5} {:>8}\n", "crowd", "frames", "p10", "p50",
                           "p90", "p10", "p50", "p90", "contact");
  bool recorded_shown = false;
  for (const std::string& name : sim_configs) {
    const crowds::FreeRun run = crowds::free_run(r, sim::load_sim_config(paths.sim(name)), radius_m);
    if (!recorded_shown) std::cout << shape_row("recorded", run.recorded);
    recorded_shown = true;
    std::cout << shape_row("socnav (" + name + ")", run.simulated);
  }
}

}  // namespace

void add_crowds_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("crowds", "inspect a recording of real pedestrians (ETH/UCY text form)");
  cmd->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* info = cmd->add_subcommand("info", "frames, people, area, density over time and walking speeds");
  info->add_option("file", *file, "recording: rows 'frame id x y', e.g. data/eth_ucy/biwi_eth.txt")->required();
  info->callback([file] { print_info(*file); });
  auto* predict = cmd->add_subcommand(
      "predict", "ADE and FDE of constant velocity and social force, 12 frames (4.8 s) from 8 (3.2 s)");
  predict->add_option("file", *file, "recording: rows 'frame id x y'")->required();
  auto sim_config = std::make_shared<std::string>("paper");
  predict->add_option("--sim-config", *sim_config, "the social force model's preset or YAML file, e.g. eth_ucy")
      ->capture_default_str();
  predict->callback([file, sim_config, &global] { print_prediction(*file, global.configs_dir, *sim_config); });
  auto sim_configs = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"paper"});
  auto radius_m = std::make_shared<double>(0.25);
  auto* compare = cmd->add_subcommand(
      "compare", "speeds, distance to the nearest neighbour and near contacts, recorded and as socnav's pedestrians");
  compare->add_option("file", *file, "recording: rows 'frame id x y'")->required();
  compare->add_option("--sim-config", *sim_configs, "pedestrian model preset or YAML file; repeat for more")
      ->capture_default_str();
  compare->add_option("--radius-m", *radius_m, "body radius of everyone, metres, 0.05 to 2")
      ->check(CLI::Range(0.05, 2.0))
      ->capture_default_str();
  compare->callback(
      [file, sim_configs, radius_m, &global] { print_comparison(*file, *sim_configs, *radius_m, global.configs_dir); });
  add_crowds_calibrate_command(*cmd, global);
}

}  // namespace socnav::app
