#include <spdlog/spdlog.h>

#include <filesystem>

#include "commands.h"
#include "socnav/core/error.h"
#include "socnav/core/output.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/image_io.h"
#include "socnav/sim/episode.h"

namespace socnav::app {

void add_render_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string scenario, out, sim_config = "paper", sensor_config = "paper", platform, seed;
    int step = 0, agent = 0, width = 0, height = 0;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("render", "render what an agent's camera sees at one step of an expert episode");
  cmd->add_option("--scenario", opts->scenario, "scenario name or YAML file")->required();
  cmd->add_option("--seed", opts->seed, "episode seed, 0 to 18446744073709551615")->required();
  cmd->add_option("--step", opts->step, "control step to render (0 = the start)")
      ->required()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--out", opts->out, "output prefix: PREFIX_depth.png, PREFIX_depth_vis.png, PREFIX_rgb.png")
      ->required();
  cmd->add_option("--agent", opts->agent, "whose camera: 0 is the robot, 1.. the pedestrians")->capture_default_str();
  cmd->add_option("--width", opts->width, "image width in pixels, 1 to 8192 (default: the sensor config's)")
      ->check(CLI::Range(1, 8192));
  cmd->add_option("--height", opts->height, "image height in pixels, 1 to 8192 (default: the sensor config's)")
      ->check(CLI::Range(1, 8192));
  cmd->add_flag("--force", opts->force, "replace existing images");
  cmd->add_option("--sim-config", opts->sim_config, "pedestrian model preset or YAML file")->capture_default_str();
  cmd->add_option("--sensor-config", opts->sensor_config, "sensor preset or YAML file")->capture_default_str();
  cmd->add_option("--platform", opts->platform, "robot platform preset (default: the scenario's)");
  cmd->callback([opts, &global] {
    const std::vector<std::string> files{opts->out + "_depth.png", opts->out + "_depth_vis.png",
                                         opts->out + "_rgb.png"};
    if (opts->out.empty() || opts->out.back() == '/' || std::filesystem::is_directory(opts->out)) {
      throw Error("--out " + opts->out + ": is a prefix for file names (e.g. " +
                  (std::filesystem::path(opts->out) / "frame").string() + " writes frame_depth.png, ...)");
    }
    for (const std::string& f : files) {
      check_output_file(f);
      refuse_to_replace(f, "an image", opts->force);
    }
    const sim::ConfigPaths paths{global.configs_dir};
    sim::World world(sim::load_world_spec(paths, opts->scenario, opts->sim_config, opts->platform));
    sensors::SensorConfig sensor = sensors::load_sensor_config(paths.resolve("sensors", opts->sensor_config));
    if (opts->width > 0) sensor.camera.width_px = opts->width;
    if (opts->height > 0) sensor.camera.height_px = opts->height;
    sensors::DepthCamera camera(sensor.camera);

    const std::uint64_t seed = parse_seed(opts->seed);
    world.reset(seed);
    sim::require_valid_start(world, seed);
    const expert::SocialForceExpert expert;
    while (world.state().step < opts->step && !world.state().done()) world.step(expert.command(world));
    if (world.state().step < opts->step) {
      throw Error("--step " + std::to_string(opts->step) + ": this episode ends at step " +
                  std::to_string(world.state().step) + " (" + sim::to_string(world.state().outcome) + ")");
    }
    const auto& agents = world.state().agents;
    if (opts->agent < 0 || opts->agent >= int(agents.size())) {
      throw Error("--agent " + std::to_string(opts->agent) + ": this scenario has agents 0 to " +
                  std::to_string(agents.size() - 1));
    }
    const sim::AgentState& who = agents[opts->agent];
    const sim::CameraMount& mount =
        who.kind == sim::AgentKind::Robot ? world.spec().platform.camera : sensor.pedestrian_mount;
    sensors::Scene scene;
    sensors::build_scene(world.spec(), world.state(), sensor.style, scene);
    std::vector<float> depth;
    std::vector<std::uint8_t> rgb;
    camera.render(scene, sensors::mounted_pose(who, mount), depth, &rgb);
    const int w = camera.width(), h = camera.height();
    sensors::write_depth_png(files[0], depth, w, h);
    sensors::write_depth_vis_png(files[1], depth, w, h, sensor.camera.far_m);
    sensors::write_rgb_png(files[2], rgb, w, h);
    spdlog::info("{} seed {} step {}: agent {} camera, {} x {} -> {}_{{depth,depth_vis,rgb}}.png", opts->scenario, seed,
                 world.state().step, opts->agent, w, h, opts->out);
  });
}

}  // namespace socnav::app
