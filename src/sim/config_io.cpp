#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/names.h"
#include "socnav/core/text.h"
#include "socnav/sim/config.h"

namespace socnav::sim {
namespace {

constexpr double kBig = 1e6;
// a scenario is a page of YAML; the recording it names is read apart
constexpr std::uint64_t kMaxScenarioBytes = std::uint64_t(1) << 20;

SocialForceParams parse_social_force(const ConfigNode& n) {
  SocialForceParams p;
  p.lambda = n.number("lambda", 0.0, 100.0);
  p.gamma = n.number("gamma", 1e-3, 100.0);
  p.n = n.number("n", 0.0, 100.0);
  p.n_prime = n.number("n_prime", 0.0, 100.0);
  p.neighbour_range_m = n.number("neighbour_range_m", 0.0, 100.0);
  p.fov_deg = n.number("fov_deg", 1.0, 360.0);
  p.dodge_right = n.boolean("dodge_right");
  n.reject_unknown_keys();
  return p;
}

PedestrianDynamics parse_dynamics(const ConfigNode& n) {
  PedestrianDynamics d;
  d.k_soc = n.number("k_soc", 0.0, 1000.0);
  d.k_des = n.number("k_des", 0.0, 1000.0);
  d.k_obs = n.number("k_obs", 0.0, 1000.0);
  d.obstacle.sigma_m = n.number("obstacle_sigma_m", 1e-3, 10.0, d.obstacle.sigma_m);
  d.obstacle.range_m = n.number("obstacle_range_m", 0.0, 100.0, d.obstacle.range_m);
  d.velocity_retention = n.number("velocity_retention", 0.0, 1.0);
  d.max_turn_rate_dps = n.number("max_turn_rate_dps", 1.0, 100000.0);
  d.target_switch_radius_m = n.number("target_switch_radius_m", 0.0, 100.0);
  // optional, so that sim configs written before it existed load as they ran
  if (n.has("contact")) {
    const ConfigNode c = n.child("contact");
    d.contact.enabled = c.boolean("enabled");
    d.contact.sweeps = static_cast<int>(c.integer("sweeps", 1, 100, d.contact.sweeps));
    c.reject_unknown_keys();
  }
  n.reject_unknown_keys();
  return d;
}

// optional, so that sim configs written before obstacles existed still load
StaticObstacleForceParams parse_static_obstacles(const ConfigNode& root) {
  StaticObstacleForceParams o;
  if (!root.has("obstacles")) return o;
  const ConfigNode n = root.child("obstacles");
  o.k = n.number("k", 0.0, 1000.0);
  o.sigma_m = n.number("sigma_m", 1e-3, 10.0);
  o.range_m = n.number("range_m", 0.0, 100.0);
  o.k_tangential = n.number("k_tangential", 0.0, 100.0);
  o.keep_right = n.number("keep_right", 0.0, 10.0);
  n.reject_unknown_keys();
  return o;
}

GroupDynamics parse_groups(const ConfigNode& n) {
  GroupDynamics g;
  g.k_coherence = n.number("k_coherence", 0.0, 1000.0);
  g.k_repulsion = n.number("k_repulsion", 0.0, 1000.0);
  g.ramp_m = n.number("ramp_m", 1e-3, 10.0);
  n.reject_unknown_keys();
  return g;
}

EpisodeRules parse_episode(const ConfigNode& n) {
  EpisodeRules e;
  e.goal_radius_m = n.number("goal_radius_m", 0.01, 10.0);
  e.on_collision =
      n.choice("on_collision", {"end", "count"}) == "end" ? CollisionPolicy::EndEpisode : CollisionPolicy::Count;
  e.max_recorded_agent_steps = n.integer("max_recorded_agent_steps", 1, 1000000000, e.max_recorded_agent_steps);
  n.reject_unknown_keys();
  return e;
}

Interval angle_interval(const ConfigNode& n, const std::string& key) {
  return n.interval(key, -720.0, 720.0, Interval{0.0, 0.0});
}

PoseSampler parse_pose(const ConfigNode& n) {
  PoseSampler p;
  p.x = n.interval("x", -kBig, kBig);
  p.y = n.interval("y", -kBig, kBig);
  p.heading_deg = angle_interval(n, "heading_deg");
  n.reject_unknown_keys();
  return p;
}

PointSampler parse_point(const ConfigNode& n) {
  PointSampler p;
  p.x = n.interval("x", -kBig, kBig);
  p.y = n.interval("y", -kBig, kBig);
  n.reject_unknown_keys();
  return p;
}

ObstacleSpawn parse_obstacle(const ConfigNode& n) {
  ObstacleSpawn o;
  o.shape = n.choice("shape", {"box", "cylinder"}) == "box" ? ObstacleShape::Box : ObstacleShape::Cylinder;
  o.centre = parse_point(n.child("centre"));
  if (o.shape == ObstacleShape::Box) {
    const ConfigNode size = n.child("size_m");
    o.size_x_m = size.interval("x", 0.01, 1000.0);
    o.size_y_m = size.interval("y", 0.01, 1000.0);
    size.reject_unknown_keys();
    o.yaw_deg = angle_interval(n, "yaw_deg");
  } else {
    o.radius_m = n.interval("radius_m", 0.01, 100.0);
  }
  o.height_m = n.number("height_m", 0.01, 100.0, o.height_m);
  n.reject_unknown_keys();
  return o;
}

RecordedCrowdSpec parse_crowd(const ConfigNode& n) {
  RecordedCrowdSpec c;
  c.recording_path = n.reference("recording");
  c.mode = n.choice("mode", {"replay", "reactive"}) == "replay" ? CrowdMode::Replay : CrowdMode::Reactive;
  c.window_start_s = n.interval("window_start_s", 0.0, kBig);
  c.rotate_deg = n.number("rotate_deg", -360.0, 360.0, c.rotate_deg);
  if (n.has("translate_m")) {
    const std::vector<double> xy = n.numbers("translate_m", 2, -kBig, kBig);
    c.translate_m = Vec2(xy[0], xy[1]);
  }
  c.radius_m = n.number("radius_m", 0.05, 2.0, c.radius_m);
  c.waypoint_spacing_m = n.number("waypoint_spacing_m", 0.1, 100.0, c.waypoint_spacing_m);
  n.reject_unknown_keys();
  Recording people;
  try {
    people = load_recording(c.recording_path);
  } catch (const Error& e) {
    n.fail("recording", std::string("does not load: ") + e.what());
  }
  if (c.window_start_s.hi > people.duration_s()) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", people.duration_s());
    n.fail("window_start_s", std::string("must end within the recording's ") + seconds + " s");
  }
  c.people = std::make_shared<const Recording>(transformed(std::move(people), deg_to_rad(c.rotate_deg), c.translate_m));
  return c;
}

Segment parse_wall(const ConfigNode& layout, std::size_t i, const std::vector<double>& xy) {
  Segment s{Vec2(xy[0], xy[1]), Vec2(xy[2], xy[3])};
  if ((s.b - s.a).norm() < 1e-9) layout.fail("walls[" + std::to_string(i) + "]", "has zero length");
  return s;
}

/// The `name` key of a scenario or platform: it names the files of its episodes.
std::string path_name(const ConfigNode& n) {
  const std::string name = n.text("name");
  if (const std::string problem = path_name_problem(name); !problem.empty()) n.fail("name", problem);
  return name;
}

}  // namespace

SimConfig parse_sim_config(const ConfigNode& root) {
  SimConfig c;
  c.social_force = parse_social_force(root.child("social_force"));
  c.dynamics = parse_dynamics(root.child("dynamics"));
  c.dynamics.static_obstacles = parse_static_obstacles(root);
  c.groups = parse_groups(root.child("groups"));
  c.episode = parse_episode(root.child("episode"));
  const ConfigNode timing = root.child("timing");
  c.control_dt_s = timing.number("control_dt_s", 0.01, 1.0);
  c.substeps = static_cast<int>(timing.integer("substeps", 1, 100));
  timing.reject_unknown_keys();
  root.reject_unknown_keys();
  return c;
}

SimConfig load_sim_config(const std::string& path) { return parse_sim_config(ConfigNode::load_file(path)); }

PlatformSpec load_platform(const std::string& path) { return parse_platform(ConfigNode::load_file(path)); }

PlatformSpec parse_platform(const ConfigNode& n) {
  PlatformSpec p;
  p.name = path_name(n);
  p.max_speed_mps = n.number("max_speed_mps", 0.01, 10.0);
  p.max_turn_rate_rps = n.number("max_turn_rate_rps", 0.01, 50.0);
  p.max_accel_mps2 = n.number("max_accel_mps2", 0.01, 100.0);
  p.max_angular_accel_rps2 = n.number("max_angular_accel_rps2", 0.01, 1000.0);
  p.radius_m = n.number("radius_m", 0.01, 5.0);
  p.height_m = n.number("height_m", 0.05, 5.0);
  p.heading_gain_per_s = n.number("heading_gain_per_s", 0.01, 100.0);
  p.camera = parse_camera_mount(n.child("camera"));
  n.reject_unknown_keys();
  return p;
}

std::string platform_summary(const PlatformSpec& p) {
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, " (%g m/s, camera %g m)", p.max_speed_mps, p.camera.height_m);
  return p.name + numbers;
}

std::string platform_yaml(const PlatformSpec& p) {
  const auto n = exact_number;
  return "name: \"" + p.name + "\"\n" + "max_speed_mps: " + n(p.max_speed_mps) + "\n" +
         "max_turn_rate_rps: " + n(p.max_turn_rate_rps) + "\n" + "max_accel_mps2: " + n(p.max_accel_mps2) + "\n" +
         "max_angular_accel_rps2: " + n(p.max_angular_accel_rps2) + "\n" + "radius_m: " + n(p.radius_m) + "\n" +
         "height_m: " + n(p.height_m) + "\n" + "heading_gain_per_s: " + n(p.heading_gain_per_s) + "\n" + "camera:\n" +
         "  height_m: " + n(p.camera.height_m) + "\n" + "  forward_offset_m: " + n(p.camera.forward_offset_m) + "\n" +
         "  pitch_deg: " + n(p.camera.pitch_deg) + "\n";
}

CameraMount parse_camera_mount(const ConfigNode& n) {
  CameraMount m;
  m.height_m = n.number("height_m", 0.01, 5.0);
  m.forward_offset_m = n.number("forward_offset_m", -5.0, 5.0);
  m.pitch_deg = n.number("pitch_deg", -89.0, 89.0);
  n.reject_unknown_keys();
  return m;
}

ScenarioSpec parse_scenario(const ConfigNode& root) {
  ScenarioSpec s;
  s.name = path_name(root);
  s.description = root.text("description");
  root.text("label", "");  // the paper's (a)-(f), read by scenario_names() for ordering
  s.timeout_s = root.number("timeout_s", 0.1, 3600.0);
  s.timeout_reference_speed_mps = root.number("timeout_reference_speed_mps", 0.01, 10.0, s.timeout_reference_speed_mps);
  // each wall a row [x0, y0, x1, y1]
  const ConfigNode layout = root.child("layout");
  const auto rows = layout.number_rows("walls", 4, -kBig, kBig);
  for (std::size_t i = 0; i < rows.size(); ++i) s.walls.push_back(parse_wall(layout, i, rows[i]));
  layout.reject_unknown_keys();

  const ConfigNode robot = root.child("robot");
  s.robot.platform = robot.reference("platform");
  s.robot.start = parse_pose(robot.child("start"));
  s.robot.goal = parse_point(robot.child("goal"));
  robot.reject_unknown_keys();

  for (const ConfigNode& p : root.children("pedestrians")) {
    PedestrianSpawn spawn;
    spawn.start = parse_pose(p.child("start"));
    spawn.goal = parse_point(p.child("goal"));
    spawn.speed_mps = p.interval("speed_mps", 0.05, 5.0);
    spawn.radius_m = p.number("radius_m", 0.05, 2.0, spawn.radius_m);
    p.reject_unknown_keys();
    s.pedestrians.push_back(spawn);
  }
  for (const ConfigNode& g : root.children("groups")) {
    GroupSpawn spawn;
    spawn.size = static_cast<int>(g.integer("size", 2, 10));
    spawn.spacing_m = g.interval("spacing_m", 0.1, 10.0);
    spawn.start = parse_pose(g.child("start"));
    spawn.goal = parse_point(g.child("goal"));
    spawn.speed_mps = g.interval("speed_mps", 0.05, 5.0);
    spawn.radius_m = g.number("radius_m", 0.05, 2.0, spawn.radius_m);
    if (spawn.spacing_m.lo < 2.0 * spawn.radius_m) {
      g.fail("spacing_m", "must be at least twice radius_m (members would overlap)");
    }
    g.reject_unknown_keys();
    s.groups.push_back(spawn);
  }
  for (const ConfigNode& o : root.children("obstacles")) s.obstacles.push_back(parse_obstacle(o));
  if (root.has("crowd")) s.crowd = parse_crowd(root.child("crowd"));
  for (const auto seed : root.integers("test_seeds", 0, std::int64_t(1) << 62)) {
    s.test_seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  if (s.test_seeds.empty()) root.fail("test_seeds", "must list at least one seed");
  root.reject_unknown_keys();
  return s;
}

ScenarioSpec load_scenario(const std::string& path) {
  // a variant (a recorded crowd in another mode) may name its scenario as `base`
  return parse_scenario(ConfigNode::parse(resolve_base(read_file(path, kMaxScenarioBytes), path), path));
}

namespace {

/// " (did you mean 'passing'?)" for the preset in `folder` nearest to `name`, or the
/// presets there when none is near.
std::string known_names(const std::string& folder, const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".yaml") names.push_back(it->path().stem().string());
  }
  if (names.empty()) return "";
  std::sort(names.begin(), names.end());
  if (const std::string best = nearest_word(name, names); !best.empty()) return " (did you mean '" + best + "'?)";
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  return " (known: " + all + ")";
}

std::string resolve(const std::string& root, const std::string& folder, const std::string& name_or_path,
                    const std::string& what) {
  namespace fs = std::filesystem;
  const bool is_path = name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".yaml";
  const std::string path = is_path ? name_or_path : root + "/" + folder + "/" + name_or_path + ".yaml";
  if (!fs::exists(path)) {
    throw Error("unknown " + what + " '" + name_or_path + "': no file " + path +
                (is_path ? "" : known_names(root + "/" + folder, name_or_path)));
  }
  return path;
}

}  // namespace

std::string ConfigPaths::resolve(const std::string& folder, const std::string& n) const {
  return sim::resolve(root, folder, n, folder + " preset");
}
std::string ConfigPaths::scenario(const std::string& n) const { return sim::resolve(root, "scenarios", n, "scenario"); }
std::string ConfigPaths::platform(const std::string& n) const { return sim::resolve(root, "platforms", n, "platform"); }
std::string ConfigPaths::sim(const std::string& n) const { return sim::resolve(root, "sim", n, "sim config"); }

std::vector<std::string> ConfigPaths::scenario_names() const {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(root) / "scenarios";
  if (!fs::is_directory(dir)) throw Error("no scenario folder " + dir.string());
  std::vector<std::pair<std::string, std::string>> labelled;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const ConfigNode n = ConfigNode::load_file(entry.path().string());
    labelled.emplace_back(n.text("label", "~"), entry.path().stem().string());
  }
  std::sort(labelled.begin(), labelled.end());
  std::vector<std::string> names;
  for (const auto& [label, name] : labelled) names.push_back(name);
  return names;
}

const char* to_string(CrowdMode mode) { return mode == CrowdMode::Replay ? "replay" : "reactive"; }

double episode_timeout_s(const WorldSpec& spec) {
  const double stretch = spec.scenario.timeout_reference_speed_mps / spec.platform.max_speed_mps;
  return spec.scenario.timeout_s * std::max(1.0, stretch);
}

WorldSpec load_world_spec(const ConfigPaths& paths, const std::string& scenario, const std::string& sim_config,
                          const std::string& platform_override) {
  WorldSpec spec;
  spec.scenario = load_scenario(paths.scenario(scenario));
  spec.sim = load_sim_config(paths.sim(sim_config));
  spec.platform =
      load_platform(paths.platform(platform_override.empty() ? spec.scenario.robot.platform : platform_override));
  return spec;
}

}  // namespace socnav::sim
