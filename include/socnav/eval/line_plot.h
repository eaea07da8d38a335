#pragma once
/// @file
/// Line plots with shaded +- one standard deviation bands (Cairo; PNG or SVG by the file's extension), e.g. the paper's
/// Fig. 6 of training losses per epoch.

#include <string>
#include <vector>

namespace socnav::eval {

struct Series {
  std::string name;
  double r = 0, g = 0, b = 0;
  std::vector<double> x, mean;
  /// Empty for no band.
  std::vector<double> std;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_y = false;
  std::vector<Series> series;
};

/// Writes the panels side by side, `columns` a row (0: all in one), as one PNG or SVG (by
/// `path`'s extension), atomically. Each panel's legend sits below it.
void write_line_plot(const std::string& path, const std::vector<PlotPanel>& panels, int columns = 0);

/// The tick values of a log axis from `lo` to `hi` (both > 0): the decades, and 2 and 5
/// times them, or every mantissa 1-9 where that gives fewer than three, so that an axis
/// within one decade still reads (the BC losses span 0.03-0.09).
std::vector<double> log_axis_ticks(double lo, double hi);

}  // namespace socnav::eval
