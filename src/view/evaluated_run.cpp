#include "socnav/view/evaluated_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <list>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "socnav/core/config.h"
#include "socnav/core/csv.h"
#include "socnav/core/json.h"
#include "socnav/core/names.h"
#include "socnav/eval/metrics.h"
#include "socnav/eval/report_page.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/image_io.h"
#include "socnav/sensors/scene.h"
#include "socnav/sim/config.h"

namespace socnav::view {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

/// The evaluation folder `dir` names: itself, or a run folder's eval/.
std::string evaluation_folder(const std::string& dir) {
  if (fs::is_regular_file(fs::path(dir) / "summary.json")) return dir;
  if (fs::is_regular_file(fs::path(dir) / "eval" / "summary.json")) return (fs::path(dir) / "eval").string();
  if (!fs::exists(dir)) throw Error(dir + ": no such folder");
  throw Error(dir + ": neither an evaluation folder (no summary.json) nor a run folder with eval/summary.json");
}

/// What renders an episode again: the sensor config and the platforms the evaluation
/// recorded, or (an evaluation made before it recorded them) the presets of those names.
struct Rendering {
  sensors::SensorConfig sensors;
  std::map<std::string, sim::PlatformSpec> platforms;
};

Rendering rendering_of(const nlohmann::json& summary, const std::string& summary_path, const std::string& configs_dir) {
  Rendering r;
  const sim::ConfigPaths paths{configs_dir};
  const auto recorded = summary.find("rendering");
  if (recorded == summary.end()) {
    r.sensors = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
    for (const auto& [scenario, names] : summary.at("platforms").items()) {
      for (const auto& name : names) {
        const std::string n = name.get<std::string>();
        if (!r.platforms.count(n)) r.platforms[n] = sim::load_platform(paths.platform(n));
      }
    }
    return r;
  }
  const std::string origin = summary_path + " (rendering.";
  r.sensors = sensors::parse_sensor_config(
      ConfigNode::parse(recorded->at("sensor_config").get<std::string>(), origin + "sensor_config)"));
  for (const auto& [name, yaml] : recorded->at("platforms").items()) {
    r.platforms[name] =
        sim::parse_platform(ConfigNode::parse(yaml.get<std::string>(), origin + "platforms." + name + ")"));
  }
  return r;
}

/// The episodes of one evaluated set (the test seeds, or random/) from its episodes.csv.
std::vector<EpisodeEntry> episodes_of(const std::string& folder, const std::string& set) {
  const std::string path = folder + "/episodes.csv";
  const std::vector<std::vector<std::string>> table = read_csv_table(path);
  const std::vector<std::string>& header = table.front();
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw Error(path + ": has no column '" + std::string(name) + "'");
    return std::size_t(it - header.begin());
  };
  const std::size_t policy = column("policy"), scenario = column("scenario"), seed = column("seed"),
                    outcome = column("outcome"), collisions = column("collisions"), steps = column("steps"),
                    min_dist = column("min_dist_m"), travel = column("travel_time_s");
  std::vector<EpisodeEntry> entries;
  for (std::size_t row = 1; row < table.size(); ++row) {
    const std::vector<std::string>& f = table[row];
    const auto number = [&](std::size_t c) {
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || *end != '\0' || !std::isfinite(v)) {
        throw Error(path + ": line " + std::to_string(row + 1) + ": " + header[c] + " '" + f[c] +
                    "' is not a finite number");
      }
      return v;
    };
    // a count: whole, and small enough for an int
    const auto count = [&](std::size_t c) {
      const double v = number(c);
      if (v < 0 || v > 1e9 || v != std::floor(v)) {
        throw Error(path + ": line " + std::to_string(row + 1) + ": " + header[c] + " '" + f[c] +
                    "' is not a count in [0, 1000000000]");
      }
      return int(v);
    };
    // the policy, scenario and seed name the episode's trajectory file
    const auto name = [&](std::size_t c) {
      if (const std::string problem = path_name_problem(f[c]); !problem.empty()) {
        throw Error(path + ": line " + std::to_string(row + 1) + ": " + header[c] + " " + problem);
      }
      return f[c];
    };
    EpisodeEntry e;
    e.set = set;
    e.policy = name(policy);
    e.scenario = name(scenario);
    e.seed = name(seed);
    e.outcome = f[outcome];
    e.collisions = count(collisions);
    e.steps = count(steps);
    e.min_dist_m = number(min_dist);
    e.travel_time_s = f[travel].empty() ? -1.0 : number(travel);
    e.id = set + "/" + e.policy + "/" + e.scenario + "/" + e.seed;
    entries.push_back(std::move(e));
  }
  return entries;
}

/// The camera as the page draws its frames: size, field of view, range and the colours of
/// depth, 256 steps from 0 to far_m (socnav render's: sensors::depth_colour), and of no return.
ordered_json camera_json(const sensors::CameraConfig& c) {
  ordered_json colours = ordered_json::array();
  for (int i = 0; i < 256; ++i) {
    const auto rgb = sensors::depth_colour(float(std::max(1e-6, c.far_m * i / 255.0)), c.far_m);
    colours.push_back({rgb[0], rgb[1], rgb[2]});
  }
  const auto none = sensors::depth_colour(0.0f, c.far_m);
  return {{"width_px", c.width_px}, {"height_px", c.height_px}, {"hfov_deg", c.hfov_deg},
          {"far_m", c.far_m},       {"depth_colours", std::move(colours)}, {"no_return_colour", {none[0], none[1], none[2]}}};
}

/// Closest robot-pedestrian centre distance in a frame, or null without pedestrians.
ordered_json nearest_person_m(const std::vector<sim::AgentState>& agents) {
  double d = INFINITY;
  for (std::size_t i = 1; i < agents.size(); ++i) d = std::min(d, (agents[i].position - agents[0].position).norm());
  return std::isfinite(d) ? ordered_json(d) : ordered_json(nullptr);
}

/// Keeps the trajectories of the episodes looked at last, parsed.
class TrajectoryCache {
 public:
  std::shared_ptr<const sim::Trajectory> get(const std::string& path) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = recent_.begin(); it != recent_.end(); ++it) {
      if (it->first != path) continue;
      recent_.splice(recent_.begin(), recent_, it);
      return it->second;
    }
    auto t = std::make_shared<const sim::Trajectory>(eval::read_trajectory(path));
    recent_.emplace_front(path, t);
    if (recent_.size() > kKept) recent_.pop_back();
    return t;
  }

 private:
  static constexpr std::size_t kKept = 32;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const sim::Trajectory>>> recent_;
};

}  // namespace

struct EvaluatedRun::Impl {
  std::string dir;
  /// A trajectory file shown alone (`socnav view FILE.json`); empty for an evaluation.
  std::string single_file;
  Rendering rendering;
  std::vector<EpisodeEntry> episodes;
  std::map<std::string, std::size_t> by_id;
  std::vector<std::string> policies, scenarios;
  std::string episodes_json;
  mutable TrajectoryCache trajectories;
  // one camera and scene, for one frame at a time
  mutable std::mutex camera_mutex;
  mutable std::optional<sensors::DepthCamera> camera;
  mutable sensors::Scene scene;
  mutable std::vector<float> depth;
  mutable std::vector<std::uint8_t> rgb;

  std::string set_folder(const std::string& set) const { return set == "test" ? dir : dir + "/" + set; }
  std::string trajectory_path(const EpisodeEntry& e) const {
    if (!single_file.empty()) return single_file;
    return set_folder(e.set) + "/trajectories/" + e.policy + "/" + e.scenario + "_" + e.seed + ".json";
  }
  /// The episode's trajectory, parsed once it is checked: a file inside the folder (a
  /// symbolic link out of it is not followed) and of a size an evaluation writes (the
  /// parse takes about 20 times the file's size in memory).
  std::shared_ptr<const sim::Trajectory> trajectory(const EpisodeEntry& e) const {
    namespace fs = std::filesystem;
    constexpr std::uintmax_t kMaxBytes = 16u << 20;
    const std::string path = trajectory_path(e);
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    if (!ec) {
      const fs::path within = real.lexically_relative(fs::canonical(dir, ec));
      if (ec || within.empty() || *within.begin() == "..") {
        throw Error(path + ": leads out of the evaluation folder (a symbolic link?): not served");
      }
      const std::uintmax_t bytes = fs::file_size(real, ec);
      if (!ec && bytes > kMaxBytes) {
        throw Error(path + ": " + std::to_string(bytes >> 20) + " MB, more than the viewer reads (" +
                    std::to_string(kMaxBytes >> 20) + " MB)");
      }
    }
    return trajectories.get(path);
  }
  /// `socnav view FILE.json`: one trajectory (of `socnav simulate`, or one an evaluation
  /// wrote) as a run of one episode, its frames rendered with the paper camera and the
  /// preset of its platform. Its policy: the folder's name inside an evaluation's
  /// trajectories/POLICY/, else the expert, which drives `simulate`.
  void open_trajectory_file(const std::string& file, const std::string& configs_dir) {
    // the file is the run: what the page and the start-up line name
    single_file = file;
    dir = file;
    const sim::ConfigPaths paths{configs_dir};
    rendering.sensors = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
    const fs::path folder = fs::path(file).parent_path();
    const std::string policy =
        folder.parent_path().filename() == "trajectories" && path_name_problem(folder.filename().string()).empty()
            ? folder.filename().string()
            : "expert";
    EpisodeEntry e;
    e.set = "test";
    e.policy = policy;
    const std::shared_ptr<const sim::Trajectory> t = trajectory(e);
    // the scenario names the episode (POLICY/SCENARIO/SEED); a platform without a preset
    // leaves the map and the plots, not the frames
    if (const std::string problem = path_name_problem(t->scenario); !problem.empty()) {
      throw Error(file + ": scenario " + problem);
    }
    const fs::path preset = fs::path(configs_dir) / "platforms" / (t->platform + ".yaml");
    if (path_name_problem(t->platform).empty() && fs::is_regular_file(preset)) {
      rendering.platforms[t->platform] = sim::load_platform(preset.string());
    }
    const eval::EpisodeMetrics metrics = eval::compute_metrics(
        *t, eval::MetricsConfig::for_sim(sim::load_sim_config(paths.resolve("sim", "paper"))), policy);
    e.scenario = t->scenario;
    e.seed = std::to_string(t->seed);
    e.outcome = eval::to_string(metrics.outcome);
    e.collisions = metrics.collisions;
    e.steps = metrics.steps;
    e.min_dist_m = metrics.min_dist_m.value_or(std::nan(""));  // no pedestrian: null in the table
    e.travel_time_s = metrics.travel_time_s.value_or(-1.0);
    e.id = e.set + "/" + e.policy + "/" + e.scenario + "/" + e.seed;
    episodes = {e};
    policies = {e.policy};
    scenarios = {e.scenario};
  }
  /// The episode table as `/api/episodes` serves it (made once: the run does not change).
  std::string table_json() const {
    ordered_json list = ordered_json::array();
    for (const EpisodeEntry& e : episodes) {
      list.push_back({{"id", e.id},
                      {"set", e.set},
                      {"policy", e.policy},
                      {"scenario", e.scenario},
                      {"seed", e.seed},
                      {"outcome", e.outcome},
                      {"collisions", e.collisions},
                      {"steps", e.steps},
                      {"min_dist_m", e.min_dist_m},
                      {"travel_time_s", e.travel_time_s < 0 ? ordered_json(nullptr) : ordered_json(e.travel_time_s)}});
    }
    std::vector<std::string> outcomes;
    for (const EpisodeEntry& e : episodes) {
      if (std::find(outcomes.begin(), outcomes.end(), e.outcome) == outcomes.end()) outcomes.push_back(e.outcome);
    }
    const ordered_json j = {{"run", dir},           {"camera", camera_json(rendering.sensors.camera)},
                            {"policies", policies}, {"scenarios", scenarios},
                            {"outcomes", outcomes}, {"episodes", std::move(list)}};
    return j.dump();
  }
};

EvaluatedRun::EvaluatedRun(const std::string& dir, const std::string& configs_dir) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (fs::is_regular_file(dir)) {
    m.open_trajectory_file(dir, configs_dir);
    m.by_id[m.episodes.front().id] = 0;
    m.episodes_json = m.table_json();
    m.camera.emplace(m.rendering.sensors.camera);
    return;
  }
  m.dir = evaluation_folder(dir);
  const std::string summary_path = m.dir + "/summary.json";
  const nlohmann::json summary = eval::read_evaluation_summary(summary_path);
  try {
    m.rendering = rendering_of(summary, summary_path, configs_dir);
    for (const auto& p : summary.at("policies")) m.policies.push_back(p.get<std::string>());
    for (const auto& s : summary.at("scenarios")) m.scenarios.push_back(s.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw Error(summary_path + ": not an evaluation summary socnav view can read (" + e.what() + ")");
  }
  m.episodes = episodes_of(m.dir, "test");
  if (fs::is_regular_file(m.dir + "/random/episodes.csv")) {
    std::vector<EpisodeEntry> random = episodes_of(m.dir + "/random", "random");
    m.episodes.insert(m.episodes.end(), random.begin(), random.end());
  }
  for (std::size_t i = 0; i < m.episodes.size(); ++i) m.by_id[m.episodes[i].id] = i;
  m.episodes_json = m.table_json();
  m.camera.emplace(m.rendering.sensors.camera);
}

EvaluatedRun::~EvaluatedRun() = default;
EvaluatedRun::EvaluatedRun(EvaluatedRun&&) noexcept = default;

const std::string& EvaluatedRun::dir() const { return impl_->dir; }
const std::vector<EpisodeEntry>& EvaluatedRun::episodes() const { return impl_->episodes; }
int EvaluatedRun::width_px() const { return impl_->rendering.sensors.camera.width_px; }
int EvaluatedRun::height_px() const { return impl_->rendering.sensors.camera.height_px; }

const EpisodeEntry& EvaluatedRun::episode(const std::string& id) const {
  const auto it = impl_->by_id.find(id);
  if (it == impl_->by_id.end()) throw NotFound("no episode '" + id + "' in " + impl_->dir);
  return impl_->episodes[it->second];
}

const EpisodeEntry& EvaluatedRun::find(const std::string& name) const {
  if (std::count(name.begin(), name.end(), '/') == 3) return episode(name);
  for (const char* set : {"test", "random"}) {
    const auto it = impl_->by_id.find(std::string(set) + "/" + name);
    if (it != impl_->by_id.end()) return impl_->episodes[it->second];
  }
  throw NotFound("no episode '" + name + "' (POLICY/SCENARIO/SEED) in " + impl_->dir);
}

const std::string& EvaluatedRun::episodes_json() const { return impl_->episodes_json; }

std::string EvaluatedRun::episode_json(const std::string& id) const {
  const EpisodeEntry& e = episode(id);
  const std::shared_ptr<const sim::Trajectory> t = impl_->trajectory(e);
  ordered_json j = ordered_json::parse(eval::trajectory_to_json(*t));
  ordered_json steps = std::move(j["steps"]);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ordered_json& step = steps[k];
    if (!step.contains("action")) {
      step["action"] = nullptr;
      step["expert_action"] = nullptr;
    }
    step["nearest_m"] = nearest_person_m(t->frames[k]);
    step["speed_mps"] = t->frames[k].front().velocity.norm();
  }
  ordered_json agents = std::move(j["agents"]);
  for (ordered_json& a : agents) {
    if (a["kind"] != "pedestrian") continue;
    const sensors::Colour c = sensors::pedestrian_colour(a["id"].get<int>());
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c.r, c.g, c.b);
    a["colour"] = hex;
  }
  ordered_json out = {{"id", e.id},
                      {"set", e.set},
                      {"policy", e.policy},
                      {"scenario", e.scenario},
                      {"seed", e.seed},
                      {"dt_s", t->dt_s},
                      {"platform", t->platform},
                      {"camera", camera_json(impl_->rendering.sensors.camera)},
                      {"agents", std::move(agents)},
                      {"walls", std::move(j["walls"])},
                      {"obstacles", j.contains("obstacles") ? std::move(j["obstacles"]) : ordered_json::array()},
                      {"steps", std::move(steps)},
                      {"outcome", std::move(j["outcome"])}};
  out["outcome"]["result"] = e.outcome;
  return out.dump();
}

std::string EvaluatedRun::frame(const std::string& id, int step, FrameKind kind) const {
  const Impl& m = *impl_;
  const EpisodeEntry& e = episode(id);
  const std::shared_ptr<const sim::Trajectory> t = m.trajectory(e);
  if (step < 0 || std::size_t(step) >= t->frames.size()) {
    throw NotFound("step " + std::to_string(step) + " is outside episode '" + id + "' (steps 0 to " +
                   std::to_string(t->frames.size() - 1) + ")");
  }
  const auto platform = m.rendering.platforms.find(t->platform);
  if (platform == m.rendering.platforms.end()) {
    throw Error(m.trajectory_path(e) + ": platform '" + t->platform + "' is not one the evaluation recorded" +
                (m.single_file.empty() ? "" : " nor a preset in configs/platforms: its frames cannot be rendered"));
  }
  // what ObservationBuilder::update and observe do in the rollout, from the recorded state
  sim::WorldSpec spec;
  spec.scenario.walls = t->walls;
  spec.platform = platform->second;
  sim::WorldState state;
  state.t_s = t->t_s[std::size_t(step)];
  state.agents = t->frames[std::size_t(step)];
  state.obstacles = t->obstacles;
  const std::lock_guard<std::mutex> lock(m.camera_mutex);
  sensors::build_scene(spec, state, m.rendering.sensors.style, m.scene);
  const sensors::CameraPose pose = sensors::mounted_pose(state.agents.front(), spec.platform.camera);
  if (kind == FrameKind::Depth) {
    m.camera->render(m.scene, pose, m.depth);
    std::string bytes(m.depth.size() * sizeof(float), '\0');
    std::memcpy(bytes.data(), m.depth.data(), bytes.size());
    return bytes;
  }
  m.camera->render(m.scene, pose, m.depth, &m.rgb);
  return std::string(m.rgb.begin(), m.rgb.end());
}

}  // namespace socnav::view
