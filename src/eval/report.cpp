#include "socnav/eval/report.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav::eval {

using nlohmann::ordered_json;

namespace {

std::string number(double v, const char* format = "%.9g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::optional<double> ratio(const std::optional<double>& value, const std::optional<double>& reference) {
  if (!value || !reference || *reference == 0.0) return std::nullopt;
  return *value / *reference;
}

// the per-metric samples of one (scenario, policy) cell
PolicySummary summarise_cell(const std::string& scenario, const std::string& policy,
                             const std::vector<const EpisodeMetrics*>& cell) {
  PolicySummary s;
  s.scenario = scenario;
  s.policy = policy;
  s.episodes = int(cell.size());
  std::vector<double> travel, path, min_dist, intimate, personal, accel, impulse;
  for (const EpisodeMetrics* m : cell) {
    switch (m->outcome) {
      case Outcome::ReachedGoal:
        ++s.reached_goal;
        travel.push_back(*m->travel_time_s);
        path.push_back(m->path_length_m);
        break;
      case Outcome::PedestrianCollision:
        ++s.pedestrian_collisions;
        break;
      case Outcome::WallCollision:
        ++s.wall_collisions;
        break;
      case Outcome::ObstacleCollision:
        ++s.obstacle_collisions;
        break;
      case Outcome::Timeout:
        ++s.timeouts;
        break;
      case Outcome::NumericalError:
        ++s.numerical_errors;
        break;
    }
    if (m->min_dist_m) min_dist.push_back(*m->min_dist_m);
    intimate.push_back(m->intimate_time_s);
    personal.push_back(m->personal_time_s);
    accel.push_back(m->angular_accel_rps2);
    impulse.push_back(m->social_impulse_mps);
  }
  const double n = std::max(1, s.episodes);
  s.success_rate = s.reached_goal / n;
  s.collision_rate = (s.pedestrian_collisions + s.wall_collisions) / n;
  s.obstacle_collision_rate = s.obstacle_collisions / n;
  s.timeout_rate = s.timeouts / n;
  s.travel_time_s = describe(travel);
  s.path_length_m = describe(path);
  s.min_dist_m = describe(min_dist);
  s.intimate_time_s = describe(intimate);
  s.personal_time_s = describe(personal);
  s.angular_accel_rps2 = describe(accel);
  s.social_impulse_mps = describe(impulse);
  return s;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string csv_number(const std::optional<double>& v) { return v ? number(*v) : ""; }

ordered_json json_number(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

ordered_json stats_json(const Stats& s) {
  return {{"n", s.n},
          {"mean", json_number(s.mean)},
          {"std", json_number(s.std)},
          {"ci95_low", json_number(s.ci95_low())},
          {"ci95_high", json_number(s.ci95_high())},
          {"min", s.n > 0 ? ordered_json(s.min) : ordered_json(nullptr)},
          {"max", s.n > 0 ? ordered_json(s.max) : ordered_json(nullptr)}};
}

ordered_json summary_entry(const PolicySummary& s) {
  ordered_json j;
  j["episodes"] = s.episodes;
  j["counts"] = {{"reached_goal", s.reached_goal},
                 {"collision_pedestrian", s.pedestrian_collisions},
                 {"collision_wall", s.wall_collisions},
                 {"obstacle_collision", s.obstacle_collisions},
                 {"timeout", s.timeouts},
                 {"numerical_error", s.numerical_errors}};
  j["rates"] = {{"success", s.success_rate},
                {"collision", s.collision_rate},
                {"obstacle_collision", s.obstacle_collision_rate},
                {"timeout", s.timeout_rate}};
  j["metrics"] = {{"min_dist_m", stats_json(s.min_dist_m)},
                  {"travel_time_s", stats_json(s.travel_time_s)},
                  {"path_length_m", stats_json(s.path_length_m)},
                  {"intimate_time_s", stats_json(s.intimate_time_s)},
                  {"personal_time_s", stats_json(s.personal_time_s)},
                  {"angular_accel_rps2", stats_json(s.angular_accel_rps2)},
                  {"social_impulse_mps", stats_json(s.social_impulse_mps)}};
  j["ratios"] = {{"min_dist", json_number(s.min_dist_ratio)}, {"travel_time", json_number(s.travel_time_ratio)}};
  return j;
}

// "0.83 +- 0.05", "0.83" for one value, "-" for none
std::string mean_ci(const Stats& s) {
  if (!s.mean) return "-";
  std::string text = number(*s.mean, "%.2f");
  if (s.ci95_half) text += " +- " + number(*s.ci95_half, "%.2f");
  return text;
}

std::string optional_text(const std::optional<double>& v) { return v ? number(*v, "%.2f") : "-"; }

void check_sets(const std::vector<EpisodeSet>& sets) {
  if (sets.empty()) throw Error("evaluation: no episode set given (need one per policy and scenario)");
  std::set<std::pair<std::string, std::string>> seen;
  for (const EpisodeSet& set : sets) {
    const std::string name = "evaluation: policy '" + set.policy + "' on scenario '" + set.scenario + "'";
    if (set.trajectories.empty()) throw Error(name + ": no episode (need at least 1)");
    if (!seen.insert({set.policy, set.scenario}).second) throw Error(name + ": given twice (must be once)");
    for (const sim::Trajectory& t : set.trajectories) {
      if (t.scenario != set.scenario) {
        throw Error(name + ": holds a trajectory of scenario '" + t.scenario + "' (seed " + std::to_string(t.seed) +
                    ")");
      }
    }
  }
}

void add_unique(std::vector<std::string>& list, const std::string& name) {
  if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
}

}  // namespace

const PolicySummary* Evaluation::find(const std::string& scenario, const std::string& policy) const {
  for (const PolicySummary& s : summaries) {
    if (s.scenario == scenario && s.policy == policy) return &s;
  }
  return nullptr;
}

std::vector<PolicySummary> summarise(const std::vector<EpisodeMetrics>& episodes,
                                     const std::vector<std::string>& policies,
                                     const std::vector<std::string>& scenarios, const std::string& reference_policy) {
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeMetrics*>> cells;
  for (const EpisodeMetrics& m : episodes) cells[{m.scenario, m.policy}].push_back(&m);
  std::vector<PolicySummary> out;
  for (const std::string& scenario : scenarios) {
    const std::size_t first = out.size();
    for (const std::string& policy : policies) {
      const auto cell = cells.find({scenario, policy});
      if (cell != cells.end()) out.push_back(summarise_cell(scenario, policy, cell->second));
    }
    const auto reference = std::find_if(out.begin() + long(first), out.end(),
                                        [&](const PolicySummary& s) { return s.policy == reference_policy; });
    if (reference == out.end()) continue;
    const std::optional<double> ref_dist = reference->min_dist_m.mean, ref_time = reference->travel_time_s.mean;
    for (std::size_t i = first; i < out.size(); ++i) {
      out[i].min_dist_ratio = ratio(out[i].min_dist_m.mean, ref_dist);
      out[i].travel_time_ratio = ratio(out[i].travel_time_s.mean, ref_time);
    }
  }
  return out;
}

Evaluation evaluate(const std::vector<EpisodeSet>& sets, const MetricsConfig& config) {
  config.validate();
  check_sets(sets);
  Evaluation ev;
  ev.config = config;
  for (const EpisodeSet& set : sets) {
    add_unique(ev.policies, set.policy);
    add_unique(ev.scenarios, set.scenario);
    for (const sim::Trajectory& t : set.trajectories) {
      ev.episodes.push_back(compute_metrics(t, config, set.policy));
      add_unique(ev.platforms[set.scenario], t.platform);
    }
  }
  ev.summaries = summarise(ev.episodes, ev.policies, ev.scenarios, ev.policies.front());
  return ev;
}

std::string episodes_csv(const std::vector<EpisodeMetrics>& episodes) {
  std::string csv =
      "policy,scenario,seed,outcome,collisions,steps,duration_s,min_dist_m,travel_time_s,path_length_m,"
      "intimate_time_s,personal_time_s,angular_accel_rps2,social_impulse_mps\n";
  for (const EpisodeMetrics& m : episodes) {
    const std::vector<std::string> fields = {
        csv_field(m.policy),          csv_field(m.scenario),       std::to_string(m.seed),    to_string(m.outcome),
        std::to_string(m.collisions), std::to_string(m.steps),     number(m.duration_s),      csv_number(m.min_dist_m),
        csv_number(m.travel_time_s),  number(m.path_length_m),     number(m.intimate_time_s), number(m.personal_time_s),
        number(m.angular_accel_rps2), number(m.social_impulse_mps)};
    for (std::size_t i = 0; i < fields.size(); ++i) csv += (i ? "," : "") + fields[i];
    csv += "\n";
  }
  return csv;
}

std::string summary_json(const Evaluation& ev) {
  ordered_json j;
  j["format"] = "socnav-evaluation-summary";
  j["version"] = 1;
  j["reference_policy"] = ev.policies.empty() ? ordered_json(nullptr) : ordered_json(ev.policies.front());
  j["policies"] = ev.policies;
  j["scenarios"] = ev.scenarios;
  j["platforms"] = ev.platforms;
  j["sources"] = ev.sources;
  if (!ev.sensor_config.empty()) {
    j["rendering"] = {{"sensor_config", ev.sensor_config}, {"platforms", ev.platform_specs}};
  }
  j["config"] = {{"intimate_m", ev.config.intimate_m},
                 {"personal_m", ev.config.personal_m},
                 {"k_soc", ev.config.k_soc},
                 {"interval", "95% t-based (t(0.975, n-1) * std / sqrt(n)), null for n < 2"}};
  ordered_json results = ordered_json::object();
  for (const PolicySummary& s : ev.summaries) results[s.scenario][s.policy] = summary_entry(s);
  j["results"] = std::move(results);
  return j.dump(1) + "\n";
}

std::string summary_table(const Evaluation& ev) {
  std::vector<std::vector<std::string>> rows = {{"scenario", "policy", "n", "success", "collision", "obstacle", "timeout",
                                                 "min-dist m", "travel s", "min-dist ratio", "travel ratio",
                                                 "intimate s", "personal s", "social m/s"}};
  for (const PolicySummary& s : ev.summaries) {
    rows.push_back({s.scenario, s.policy, std::to_string(s.episodes), number(s.success_rate, "%.2f"),
                    number(s.collision_rate, "%.2f"), number(s.obstacle_collision_rate, "%.2f"),
                    number(s.timeout_rate, "%.2f"), mean_ci(s.min_dist_m),
                    mean_ci(s.travel_time_s), optional_text(s.min_dist_ratio), optional_text(s.travel_time_ratio),
                    mean_ci(s.intimate_time_s), mean_ci(s.personal_time_s), mean_ci(s.social_impulse_mps)});
  }
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::ostringstream out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      // names left-aligned, numbers right-aligned
      const std::string pad(width[c] - rows[r][c].size(), ' ');
      out << (c ? "  " : "") << (c < 2 ? rows[r][c] + pad : pad + rows[r][c]);
    }
    out << "\n";
    if (r == 0) {
      std::size_t total = 2 * (width.size() - 1);
      for (const std::size_t w : width) total += w;
      out << std::string(total, '-') << "\n";
    }
  }
  out << "means +- 95% t-interval half-widths; travel time over episodes that reached the goal; ratios to '"
      << (ev.policies.empty() ? std::string("-") : ev.policies.front()) << "'\n";
  return out.str();
}

void write_report(const std::string& folder, const Evaluation& evaluation) {
  write_file_atomically(folder + "/episodes.csv", episodes_csv(evaluation.episodes));
  write_file_atomically(folder + "/summary.json", summary_json(evaluation));
}

}  // namespace socnav::eval
