#pragma once
/// @file
/// The evaluation's figures (Cairo): the paper's Fig. 7, box plots of min-dist and travel
/// time normalised by the reference policy, and its Fig. 8, every policy's test
/// trajectories per scenario. Each is written atomically as PNG or SVG, chosen by the
/// file's extension.

#include <string>
#include <vector>

#include "socnav/eval/report.h"

namespace socnav::eval {

enum class FigureFormat { Png, Svg };

/// The format `path`'s extension names (.png or .svg, either case); throws socnav::Error
/// naming the path otherwise. Call it on output paths before the rollouts.
FigureFormat check_figure_path(const std::string& path);

enum class RatioMetric { MinDist, TravelTime };

/// Fig. 7: one group per scenario (in `evaluation.scenarios` order), one box per policy
/// (one colour each: the reference green, the second blue, as the paper), of the
/// episodes' min-dist or travel time divided by the reference policy's mean on that
/// scenario. Boxes span the quartiles with the median marked; whiskers reach the farthest
/// value within 1.5 interquartile ranges, values beyond are dots. A dashed line at 1.0, a
/// legend and axis labels. Travel time uses the episodes that reached the goal; a
/// (scenario, policy) without values, or a scenario whose reference mean is absent, is
/// marked "n/a".
void write_ratio_boxplot(const std::string& path, const Evaluation& evaluation, RatioMetric metric);

/// Fig. 8: a grid of trajectory panels, one row per policy and one column per scenario
/// (orders of first appearance in `sets`), each with that policy's test episodes drawn
/// over each other and titled "<policy>: <scenario>". Uses `write_trajectory_figure`.
void write_policy_trajectories(const std::string& path, const std::vector<EpisodeSet>& sets);

}  // namespace socnav::eval
