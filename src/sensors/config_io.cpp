#include <sstream>
#include <utility>

#include "socnav/core/error.h"
#include "socnav/sensors/camera.h"

namespace socnav::sensors {

CameraConfig parse_camera_config(const ConfigNode& n) {
  CameraConfig c;
  c.width_px = int(n.integer("width_px", 1, 8192));
  c.height_px = int(n.integer("height_px", 1, 8192));
  c.hfov_deg = n.number("hfov_deg", 1e-6, 179.999999);
  c.near_m = n.number("near_m", 1e-4, 10.0);
  c.far_m = n.number("far_m", 0.1, 1000.0);
  if (c.far_m <= c.near_m) n.fail("far_m", "must be greater than near_m");
  if (n.has("noise")) {
    const ConfigNode z = n.child("noise");
    c.noise.enabled = z.boolean("enabled");
    c.noise.sigma_base_m = z.number("sigma_base_m", 0.0, 1.0);
    c.noise.sigma_per_m2 = z.number("sigma_per_m2", 0.0, 1.0);
    c.noise.dropout_probability = z.number("dropout_probability", 0.0, 1.0);
    c.noise.quantisation_m = z.number("quantisation_m", 0.0, 1.0);
    z.reject_unknown_keys();
  }
  n.reject_unknown_keys();
  return c;
}

SensorConfig load_sensor_config(const std::string& path) { return parse_sensor_config(ConfigNode::load_file(path)); }

SensorConfig parse_sensor_config(const ConfigNode& root) {
  SensorConfig s;
  s.camera = parse_camera_config(root.child("camera"));
  const ConfigNode scene = root.child("scene");
  s.style.wall_height_m = scene.number("wall_height_m", 0.1, 100.0);
  scene.reject_unknown_keys();
  s.pedestrian_mount = sim::parse_camera_mount(root.child("pedestrian_mount"));
  root.reject_unknown_keys();
  return s;
}

std::string camera_difference(const CameraConfig& a, const CameraConfig& b, bool include_noise) {
  const std::pair<const char*, std::pair<double, double>> settings[] = {
      {"width_px", {a.width_px, b.width_px}},
      {"height_px", {a.height_px, b.height_px}},
      {"hfov_deg", {a.hfov_deg, b.hfov_deg}},
      {"near_m", {a.near_m, b.near_m}},
      {"far_m", {a.far_m, b.far_m}},
      {"noise.enabled", {a.noise.enabled, b.noise.enabled}},
      {"noise.sigma_base_m", {a.noise.sigma_base_m, b.noise.sigma_base_m}},
      {"noise.sigma_per_m2", {a.noise.sigma_per_m2, b.noise.sigma_per_m2}},
      {"noise.dropout_probability", {a.noise.dropout_probability, b.noise.dropout_probability}},
      {"noise.quantisation_m", {a.noise.quantisation_m, b.noise.quantisation_m}}};
  constexpr std::size_t kGeometry = 5;  // the settings before noise.*
  std::size_t i = 0;
  for (const auto& [name, values] : settings) {
    if (!include_noise && i++ >= kGeometry) break;
    if (values.first != values.second) {
      std::ostringstream text;  // shortest form, as %g: 87, 0.05
      text << name << " " << values.first << " and " << values.second;
      return text.str();
    }
  }
  return "";
}

}  // namespace socnav::sensors
