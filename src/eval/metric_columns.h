#pragma once
// The metrics added after the paper's, as the report lists them: the social-navigation
// guidelines' and the effect on the pedestrians. One row per metric gives its
// episodes.csv column and summary.json key, the table it goes in, its heading and number
// format there, and where EpisodeMetrics and PolicySummary hold it, so that the
// aggregates, both files, the printed tables and the report page cannot disagree.

#include <optional>
#include <variant>
#include <vector>

#include "socnav/eval/report.h"

namespace socnav::eval {

/// The guidelines' metrics, or the effect on the pedestrians (against the run without the robot).
enum class MetricTable { Guidelines, Crowd };

struct MetricColumn {
  const char* key;
  MetricTable table;
  const char* heading;
  const char* format;
  std::variant<double EpisodeMetrics::*, std::optional<double> EpisodeMetrics::*, int EpisodeMetrics::*> value;
  Stats PolicySummary::*stats;
};

/// In the order of the episodes.csv columns.
inline const std::vector<MetricColumn>& metric_columns() {
  using M = EpisodeMetrics;
  using S = PolicySummary;
  constexpr MetricTable G = MetricTable::Guidelines, C = MetricTable::Crowd;
  static const std::vector<MetricColumn> columns = {
      {"near_miss_time_s", G, "near miss s", "%.2f", &M::near_miss_time_s, &S::near_miss_time_s},
      {"close_pass_time_s", G, "close pass s", "%.2f", &M::close_pass_time_s, &S::close_pass_time_s},
      {"social_zone_time_s", G, "social zone s", "%.2f", &M::social_zone_time_s, &S::social_zone_time_s},
      {"min_ttc_s", G, "min TTC s", "%.2f", &M::min_ttc_s, &S::min_ttc_s},
      {"path_efficiency", G, "efficiency", "%.3f", &M::path_efficiency, &S::path_efficiency},
      {"path_efficiency_obstacles", G, "eff. obstacles", "%.3f", &M::path_efficiency_obstacles,
       &S::path_efficiency_obstacles},
      {"path_irregularity_rad", G, "irregularity rad", "%.2f", &M::path_irregularity_rad, &S::path_irregularity_rad},
      {"time_not_moving_s", G, "not moving s", "%.2f", &M::time_not_moving_s, &S::time_not_moving_s},
      {"jerk_mps3", G, "jerk m/s3", "%.1f", &M::jerk_mps3, &S::jerk_mps3},
      {"group_intrusion_time_s", G, "in group s", "%.2f", &M::group_intrusion_time_s, &S::group_intrusion_time_s},
      {"group_intrusions", G, "group entries", "%.2f", &M::group_intrusions, &S::group_intrusions},
      {"robot_caused_collisions", G, "robot-caused", "%.2f", &M::robot_caused_collisions, &S::robot_caused_collisions},
      {"pedestrian_caused_collisions", G, "ped.-caused", "%.2f", &M::pedestrian_caused_collisions,
       &S::pedestrian_caused_collisions},
      {"ped_deviation_mean_m", C, "deviation m", "%.3f", &M::ped_deviation_mean_m, &S::ped_deviation_mean_m},
      {"ped_deviation_max_m", C, "max deviation m", "%.3f", &M::ped_deviation_max_m, &S::ped_deviation_max_m},
      {"ped_delay_s", C, "delay s", "%.2f", &M::ped_delay_s, &S::ped_delay_s},
      {"ped_extra_work_jpkg", C, "extra work J/kg", "%.3f", &M::ped_extra_work_jpkg, &S::ped_extra_work_jpkg},
  };
  return columns;
}

/// The column's value in `m`; absent where the metric is.
inline std::optional<double> value_of(const MetricColumn& c, const EpisodeMetrics& m) {
  return std::visit([&](auto member) { return std::optional<double>(m.*member); }, c.value);
}

}  // namespace socnav::eval
