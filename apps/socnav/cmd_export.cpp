#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "commands.h"
#include "front_end.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/output.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/sensors/camera.h"
#include "socnav/sim/config.h"
#include "trained_platform.h"

namespace socnav::app {
namespace {

/// "400x250" -> 400, 250.
deploy::CropRegion parse_crop(const std::string& text) {
  deploy::CropRegion crop;
  int used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &crop.width_px, &crop.height_px, &used) != 2 ||
      used != int(text.size()) || crop.width_px < 1 || crop.height_px < 1) {
    throw Error("--crop " + text + " is not WIDTHxHEIGHT in pixels (e.g. 400x250)");
  }
  return crop;
}

}  // namespace

void add_export_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string policy, out, platform, sensor_config, crop = "400x250";
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("export", learning_command_description("export"));
  cmd->add_option("--policy", opts->policy, "generator checkpoint (e.g. runs/bc/best.pt)")->required();
  cmd->add_option("--out", opts->out, "policy file to write (e.g. policy.socnav)")->required();
  cmd->add_option("--platform", opts->platform,
                  "platform preset or YAML file the policy was trained for (default: the one its checkpoint records)");
  cmd->add_option("--sensor-config", opts->sensor_config,
                  "sensor preset or YAML file it was trained with (default: the one its checkpoint records, else "
                  "paper); another camera is refused");
  cmd->add_option("--crop", opts->crop, "centred crop of the robot's depth image that covers the trained field of view")
      ->capture_default_str();
  cmd->add_flag("--force", opts->force, "replace an existing --out file");
  cmd->callback([opts, &global] {
    // every input and the output are checked before anything is written
    check_input_file(opts->policy, "checkpoint");
    const sim::ConfigPaths paths{global.configs_dir};
    deploy::ExportRequest r;
    r.checkpoint = opts->policy;
    r.out = opts->out;
    const std::optional<sim::PlatformSpec> platform = platform_for({opts->policy}, opts->platform, paths);
    if (!platform) {
      throw Error(opts->policy + " does not record the platform it was trained for (an older socnav made it): "
                  "name it with --platform");
    }
    r.platform = *platform;
    const sensors::CameraConfig camera = sensors_for({opts->policy}, opts->sensor_config, paths).config.camera;
    r.hfov_deg = camera.hfov_deg;
    r.near_m = camera.near_m;
    r.far_m = camera.far_m;
    r.crop = parse_crop(opts->crop);
    r.software = software_version();
    check_output_file(opts->out);
    refuse_to_replace(opts->out, "a file", opts->force);
    const OutputLock lock(opts->out, OutputLock::Target::File);
    const deploy::PolicyInfo info = deploy::export_policy(r);
    spdlog::info("{} -> {}: {} x {} input from a {} x {} crop, {:.0f} degrees; platform {} ({} m/s, {} rad/s, camera {} m)",
                 opts->policy, opts->out, info.model.width_px, info.model.height_px, info.preprocessing.crop.width_px,
                 info.preprocessing.crop.height_px, info.hfov_deg, info.platform.name, info.platform.max_speed_mps,
                 info.platform.max_turn_rate_rps, info.platform.camera.height_m);
  });
}

}  // namespace socnav::app
