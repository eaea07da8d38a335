#include "socnav/eval/figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "canvas.h"
#include "socnav/core/error.h"
#include "socnav/eval/trajectory_figure.h"

namespace socnav::eval {
namespace {

constexpr double kLeft = 70, kRight = 20, kTop = 64, kBottom = 50, kHeight = 440;
/// The ratio axis ends here at most: a floor policy's ratios of 3 to 5 (untrained's
/// travel time) would squash the boxes near 1 that the figure is for. Boxes beyond are
/// cut at the edge, with an arrow and their median written there.
constexpr double kRatioCeiling = 2.5;

// the paper's green for the reference and blue for the second policy, then tab10's others
constexpr std::array<std::array<double, 3>, 8> kPalette = {{{0.17, 0.63, 0.17},
                                                            {0.12, 0.47, 0.71},
                                                            {1.00, 0.50, 0.05},
                                                            {0.58, 0.40, 0.74},
                                                            {0.55, 0.34, 0.29},
                                                            {0.89, 0.47, 0.76},
                                                            {0.50, 0.50, 0.50},
                                                            {0.74, 0.74, 0.13}}};

const std::array<double, 3>& colour(std::size_t policy) { return kPalette[policy % kPalette.size()]; }

// normalised[scenario][policy]: the episodes' values over the reference mean (empty: n/a)
using Samples = std::vector<std::vector<std::vector<double>>>;

Samples normalised_samples(const Evaluation& ev, RatioMetric metric) {
  Samples out(ev.scenarios.size(), std::vector<std::vector<double>>(ev.policies.size()));
  auto value = [&](const EpisodeMetrics& m) { return metric == RatioMetric::MinDist ? m.min_dist_m : m.travel_time_s; };
  for (std::size_t s = 0; s < ev.scenarios.size(); ++s) {
    const PolicySummary* ref = ev.find(ev.scenarios[s], ev.policies.front());
    if (!ref) continue;
    const std::optional<double> mean = metric == RatioMetric::MinDist ? ref->min_dist_m.mean : ref->travel_time_s.mean;
    if (!mean || *mean == 0.0) continue;
    for (const EpisodeMetrics& m : ev.episodes) {
      if (m.scenario != ev.scenarios[s] || !value(m)) continue;
      const auto p = std::find(ev.policies.begin(), ev.policies.end(), m.policy) - ev.policies.begin();
      out[s][std::size_t(p)].push_back(*value(m) / *mean);
    }
  }
  for (auto& scenario : out) {
    for (auto& values : scenario) std::sort(values.begin(), values.end());
  }
  return out;
}

struct Plot {
  double x0, x1, y_top, y_bottom, lo, hi;
  /// The y pixel of v, kept inside the plot.
  double py(double v) const { return y_bottom - (std::clamp(v, lo, hi) - lo) / (hi - lo) * (y_bottom - y_top); }
};

Plot fit(const Samples& samples, double width) {
  double lo = 1.0, hi = 1.0;
  for (const auto& scenario : samples) {
    for (const auto& values : scenario) {
      if (values.empty()) continue;
      lo = std::min(lo, values.front());
      hi = std::max(hi, values.back());
    }
  }
  hi = std::min(hi, kRatioCeiling);
  const double pad = hi - lo > 1e-9 ? 0.08 * (hi - lo) : 0.5;
  return {kLeft, width - kRight, kTop, kHeight - kBottom, lo - pad, std::min(hi + pad, kRatioCeiling)};
}

void draw_axes(cairo_t* cr, const Plot& p, const std::string& y_label) {
  cairo_set_line_width(cr, 1.0);
  for (const double t : nice_ticks(p.lo, p.hi)) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, p.x0, p.py(t));
    cairo_line_to(cr, p.x1, p.py(t));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, p.x0 - 6, p.py(t) + 4, tick_label(t), 11, 1.0);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, p.x0, p.y_top, p.x1 - p.x0, p.y_bottom - p.y_top);
  cairo_stroke(cr);
  // the reference level
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, p.x0, p.py(1.0));
  cairo_line_to(cr, p.x1, p.py(1.0));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, 0.5 * (p.y_top + p.y_bottom));
  cairo_rotate(cr, -0.5 * kPi);
  draw_text(cr, 0, 0, y_label, 12, 0.5);
  cairo_restore(cr);
}

// one box: quartiles, median, whiskers to the farthest values within 1.5 IQR, outliers as dots
void draw_box(cairo_t* cr, const Plot& p, const std::vector<double>& v, double cx, double w,
              const std::array<double, 3>& c) {
  const double q1 = quantile(v, 0.25), med = quantile(v, 0.5), q3 = quantile(v, 0.75), iqr = q3 - q1;
  double low = q1, high = q3;
  for (const double x : v) {
    if (x >= q1 - 1.5 * iqr) low = std::min(low, x);
    if (x <= q3 + 1.5 * iqr) high = std::max(high, x);
  }
  cairo_set_line_width(cr, 1.5);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_move_to(cr, cx, p.py(low));
  cairo_line_to(cr, cx, p.py(q1));
  cairo_move_to(cr, cx, p.py(q3));
  cairo_line_to(cr, cx, p.py(high));
  cairo_move_to(cr, cx - 0.25 * w, p.py(low));
  cairo_line_to(cr, cx + 0.25 * w, p.py(low));
  cairo_move_to(cr, cx - 0.25 * w, p.py(high));
  cairo_line_to(cr, cx + 0.25 * w, p.py(high));
  cairo_stroke(cr);
  cairo_rectangle(cr, cx - 0.5 * w, p.py(q3), w, std::max(1.0, p.py(q1) - p.py(q3)));
  cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.55);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, cx - 0.5 * w, p.py(med));
  cairo_line_to(cr, cx + 0.5 * w, p.py(med));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  for (const double x : v) {
    if ((x >= low && x <= high) || x > p.hi) continue;
    cairo_arc(cr, cx, p.py(x), 2.5, 0, 2 * kPi);
    cairo_fill(cr);
  }
  if (v.back() <= p.hi) return;
  // beyond the axis: an arrow at the edge and the median
  cairo_move_to(cr, cx - 6, p.y_top + 9);
  cairo_line_to(cr, cx + 6, p.y_top + 9);
  cairo_line_to(cr, cx, p.y_top + 1);
  cairo_close_path(cr);
  cairo_fill(cr);
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", med);
  cairo_set_source_rgb(cr, 0, 0, 0);
  draw_text(cr, cx, p.y_top + 21, text, 10, 0.5);
}

/// The legend's width (as draw_legend lays it out).
double legend_width(const std::vector<std::string>& policies) {
  double w = 0.0;
  for (const std::string& p : policies) w += 23 + text_width(p, 12) + 18;
  return w;
}

void draw_legend(cairo_t* cr, const std::vector<std::string>& policies, double x) {
  for (std::size_t i = 0; i < policies.size(); ++i) {
    const auto& c = colour(i);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, 37, 18, 11);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, x + 23, 47, policies[i], 12);
    cairo_text_extents_t e;
    cairo_text_extents(cr, policies[i].c_str(), &e);
    x += 23 + e.x_advance + 18;
  }
}

}  // namespace

void write_ratio_boxplot(const std::string& path, const Evaluation& ev, RatioMetric metric) {
  check_figure_path(path);
  if (ev.scenarios.empty() || ev.policies.empty()) throw Error(path + ": a box plot needs at least one scenario");
  const Samples samples = normalised_samples(ev, metric);
  const std::string name = metric == RatioMetric::MinDist ? "min-dist" : "travel time";
  const std::string& reference = ev.policies.front();
  const std::string title = name + " normalised by the mean of " + reference;
  // wide enough for the title and the legend too: one scenario's group alone is narrower
  const double group_w = std::max({150.0, 44.0 * double(ev.policies.size()) + 30.0,
                                   (text_width(title, 15) + 20 - kLeft - kRight) / double(ev.scenarios.size()),
                                   (legend_width(ev.policies) - kRight) / double(ev.scenarios.size())});
  const double width = kLeft + kRight + group_w * double(ev.scenarios.size());
  write_canvas(path, int(width), int(kHeight), [&](cairo_t* cr) {
    const Plot p = fit(samples, width);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, 0.5 * width, 22, title, 15, 0.5);
    draw_legend(cr, ev.policies, kLeft);
    draw_axes(cr, p, name + " / mean of " + reference);
    const double box_w = 0.7 * group_w / double(ev.policies.size());
    for (std::size_t s = 0; s < ev.scenarios.size(); ++s) {
      const double gx = kLeft + group_w * double(s);
      cairo_set_source_rgb(cr, 0, 0, 0);
      draw_text(cr, gx + 0.5 * group_w, kHeight - kBottom + 18, ev.scenarios[s], 12, 0.5);
      for (std::size_t i = 0; i < ev.policies.size(); ++i) {
        const double cx = gx + 0.15 * group_w + (double(i) + 0.5) * box_w;
        if (samples[s][i].empty()) {
          cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
          draw_text(cr, cx, p.py(1.0) - 6, "n/a", 10, 0.5);
          continue;
        }
        draw_box(cr, p, samples[s][i], cx, 0.8 * box_w, colour(i));
      }
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, 0.5 * (kLeft + width - kRight), kHeight - 12, "scenario", 12, 0.5);
  });
}

void write_policy_trajectories(const std::string& path, const std::vector<EpisodeSet>& sets) {
  if (sets.empty()) throw Error(path + ": a trajectory figure needs at least one episode set");
  std::vector<std::string> policies, scenarios;
  for (const EpisodeSet& set : sets) {
    if (std::find(policies.begin(), policies.end(), set.policy) == policies.end()) policies.push_back(set.policy);
    if (std::find(scenarios.begin(), scenarios.end(), set.scenario) == scenarios.end()) {
      scenarios.push_back(set.scenario);
    }
  }
  std::vector<FigurePanel> panels(policies.size() * scenarios.size());
  for (std::size_t r = 0; r < policies.size(); ++r) {
    for (std::size_t c = 0; c < scenarios.size(); ++c)
      panels[r * scenarios.size() + c].title = policies[r] + ": " + scenarios[c];
  }
  for (const EpisodeSet& set : sets) {
    const auto r = std::size_t(std::find(policies.begin(), policies.end(), set.policy) - policies.begin());
    const auto c = std::size_t(std::find(scenarios.begin(), scenarios.end(), set.scenario) - scenarios.begin());
    for (const sim::Trajectory& t : set.trajectories) panels[r * scenarios.size() + c].episodes.push_back(&t);
  }
  write_trajectory_figure(path, panels, int(scenarios.size()));
}

}  // namespace socnav::eval
