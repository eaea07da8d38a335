#pragma once
/// @file
/// Trajectory figures in the paper's style (its Fig. 7): the robot in red, pedestrians
/// in blue, each path getting thicker from its start to its end; walls in grey.

#include <string>
#include <vector>

#include "socnav/sim/episode.h"

namespace socnav::eval {

struct FigurePanel {
  std::string title;
  /// Episodes drawn over each other in this panel (same scenario, so the same walls).
  std::vector<const sim::Trajectory*> episodes;
};

/// Draws the panels on a grid of `columns` columns and writes a PNG atomically.
void write_trajectory_figure(const std::string& path, const std::vector<FigurePanel>& panels, int columns = 3);

}  // namespace socnav::eval
