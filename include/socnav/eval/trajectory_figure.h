#pragma once
/// @file
/// Trajectory figures in the paper's style (its Fig. 8): the robot in red, pedestrians
/// in blue, each path getting thicker from its start to its end, the robot's goal as a
/// red cross, walls in grey and a scale bar (1, 2, 5 or 10 m) in every panel.

#include <cstddef>
#include <string>
#include <vector>

#include "socnav/sim/episode.h"

namespace socnav::eval {

struct FigurePanel {
  std::string title;
  /// Episodes drawn over each other in this panel (same scenario, so the same walls).
  std::vector<const sim::Trajectory*> episodes;
};

/// Draws the panels on a grid of `columns` columns, filled row by row, and writes a PNG or
/// an SVG (by `path`'s extension, see eval/figures.h) atomically. Each panel fits its
/// agents' paths with a 1 m margin at one scale for both axes.
void write_trajectory_figure(const std::string& path, const std::vector<FigurePanel>& panels, int columns = 3);

/// Where the world point `p` (metres) of panel `index` lands in that figure, pixels from
/// its top-left corner (x right, y down): for annotations and tests.
Vec2 trajectory_figure_pixel(const std::vector<FigurePanel>& panels, int columns, std::size_t index, const Vec2& p);

}  // namespace socnav::eval
