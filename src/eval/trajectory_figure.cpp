#include "socnav/eval/trajectory_figure.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "canvas.h"
#include "socnav/core/error.h"

namespace socnav::eval {
namespace {

constexpr int kPanelWidthPx = 520;
constexpr int kPanelHeightPx = 400;
constexpr int kTitlePx = 28;

struct Bounds {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
  void add(const Vec2& p) {
    if (!p.allFinite() || sim::offstage(p)) return;
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
};

// world metres to panel pixels, y up, equal scale on both axes
struct View {
  double scale = 1.0, ox = 0.0, oy = 0.0;
  double px(const Vec2& p) const { return ox + scale * p.x(); }
  double py(const Vec2& p) const { return oy - scale * p.y(); }
};

View fit_view(const FigurePanel& panel, double x0, double y0) {
  Bounds b;
  for (const sim::Trajectory* t : panel.episodes) {
    for (const auto& frame : t->frames) {
      for (const auto& a : frame) b.add(a.position);
    }
    // obstacles whole, even where nobody walks beside them
    for (const sim::Obstacle& o : t->obstacles) {
      if (o.shape == sim::ObstacleShape::Box) {
        for (const Vec2& c : sim::box_corners(o)) b.add(c);
      } else {
        b.add(o.centre - Vec2(o.radius_m, o.radius_m));
        b.add(o.centre + Vec2(o.radius_m, o.radius_m));
      }
    }
  }
  if (!std::isfinite(b.min_x)) b.add(Vec2::Zero());
  // walls can reach far beyond where anyone walks: show them only near the paths
  b.min_x -= 1.0, b.max_x += 1.0, b.min_y -= 1.0, b.max_y += 1.0;
  const double w = kPanelWidthPx - 20.0, h = kPanelHeightPx - kTitlePx - 20.0;
  View v;
  v.scale = std::min(w / (b.max_x - b.min_x), h / (b.max_y - b.min_y));
  v.ox = x0 + 10.0 + 0.5 * (w - v.scale * (b.max_x - b.min_x)) - v.scale * b.min_x;
  v.oy = y0 + kTitlePx + 10.0 + 0.5 * (h - v.scale * (b.max_y - b.min_y)) + v.scale * b.max_y;
  return v;
}

// filled footprints in the camera's obstacle colour; each episode's own (its seed placed
// them), translucent where a panel overlays several episodes
void draw_obstacles(cairo_t* cr, const View& v, const sim::Trajectory& t, double alpha) {
  cairo_set_source_rgba(cr, 150 / 255.0, 110 / 255.0, 70 / 255.0, alpha);
  for (const sim::Obstacle& o : t.obstacles) {
    if (o.shape == sim::ObstacleShape::Cylinder) {
      cairo_arc(cr, v.px(o.centre), v.py(o.centre), v.scale * o.radius_m, 0, 2 * kPi);
    } else {
      const std::vector<Vec2> corners = sim::box_corners(o);
      cairo_move_to(cr, v.px(corners[0]), v.py(corners[0]));
      for (std::size_t i = 1; i < corners.size(); ++i) cairo_line_to(cr, v.px(corners[i]), v.py(corners[i]));
      cairo_close_path(cr);
    }
    cairo_fill(cr);
  }
}

void draw_path(cairo_t* cr, const View& v, const sim::Trajectory& t, std::size_t agent, double r, double g, double b,
               double alpha) {
  const std::size_t n = t.frames.size();
  if (n < 2) return;
  cairo_set_source_rgba(cr, r, g, b, alpha);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  // thickness grows with time, as in the paper's figure, in bands of a quarter pixel: one
  // polyline per band keeps SVGs small and translucent joints free of darker dots
  constexpr double kBandPx = 0.25;
  double band_width = -1.0;
  bool pen_down = false;
  for (std::size_t k = 1; k < n; ++k) {
    const double width = 1.0 + kBandPx * std::round(5.0 / kBandPx * double(k) / double(n - 1));
    const Vec2& p0 = t.frames[k - 1][agent].position;
    const Vec2& p1 = t.frames[k][agent].position;
    // a numerical error's last frame would put the whole drawing in cairo's error state; a
    // recorded person's way onto or off the stage is no path
    if (!p0.allFinite() || !p1.allFinite() || sim::offstage(p0) || sim::offstage(p1)) {
      pen_down = false;
      continue;
    }
    if (width != band_width || !pen_down) {
      cairo_stroke(cr);
      cairo_set_line_width(cr, width);
      cairo_move_to(cr, v.px(p0), v.py(p0));
      band_width = width;
      pen_down = true;
    }
    cairo_line_to(cr, v.px(p1), v.py(p1));
  }
  cairo_stroke(cr);
  // the final footprint, to scale
  const auto& last = t.frames.back()[agent];
  if (!last.position.allFinite() || sim::offstage(last)) return;
  cairo_set_line_width(cr, 1.5);
  cairo_arc(cr, v.px(last.position), v.py(last.position), v.scale * last.radius_m, 0, 2 * kPi);
  cairo_stroke(cr);
}

/// The panel's text size: a figure of many columns is shown scaled down to a page's width
/// (report.html: about 1,100 px), where its text should still read at 11 px or more.
double text_px(int columns) {
  constexpr double kPageWidthPx = 1100.0, kSmallestOnPagePx = 11.0, kBasePx = 16.0;
  return std::max(kBasePx, kSmallestOnPagePx * columns * kPanelWidthPx / kPageWidthPx);
}

/// The title at `size`, on two lines ("policy:" above the scenario) when one is wider than
/// the panel, shrunk only if even that does not fit.
void draw_title(cairo_t* cr, const std::string& title, double x0, double y0, double size) {
  const double room = kPanelWidthPx - 20;
  const auto width = [&](const std::string& text, double px) {
    cairo_set_font_size(cr, px);
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e.x_advance;
  };
  std::vector<std::string> lines{title};
  const std::size_t colon = title.find(": ");
  if (width(title, size) > room && colon != std::string::npos) {
    lines = {title.substr(0, colon + 1), title.substr(colon + 2)};
  }
  for (const std::string& line : lines) size = std::min(size, size * room / std::max(1.0, width(line, size)));
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, size);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cairo_move_to(cr, x0 + 10, y0 + 4 + size * (1.0 + 1.15 * double(i)));
    cairo_show_text(cr, lines[i].c_str());
  }
}

// the longest round length (1, 2, 5 or 10 m) under a quarter of the panel, 0.5 m when even 1 m is longer
void draw_scale_bar(cairo_t* cr, const View& v, double x0, double y0, double size) {
  double length_m = 0.5;
  for (const double l : {1.0, 2.0, 5.0, 10.0}) {
    if (l * v.scale <= 0.25 * kPanelWidthPx) length_m = l;
  }
  const double x = x0 + 12, y = y0 + kPanelHeightPx - 0.75 * size, len = length_m * v.scale;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y - 4);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + len, y);
  cairo_line_to(cr, x + len, y - 4);
  cairo_stroke(cr);
  draw_text(cr, x + len + 6, y + 0.3 * size, tick_label(length_m) + " m", 0.75 * size);
}

void draw_panel(cairo_t* cr, const FigurePanel& panel, double x0, double y0, double text_size) {
  cairo_save(cr);
  cairo_rectangle(cr, x0, y0, kPanelWidthPx, kPanelHeightPx);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const View v = fit_view(panel, x0, y0);
  if (!panel.episodes.empty()) {
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 4.0);
    for (const Segment& w : panel.episodes.front()->walls) {
      cairo_move_to(cr, v.px(w.a), v.py(w.a));
      cairo_line_to(cr, v.px(w.b), v.py(w.b));
      cairo_stroke(cr);
    }
  }
  const double alpha = panel.episodes.size() > 1 ? 0.45 : 0.9;
  for (const sim::Trajectory* t : panel.episodes) draw_obstacles(cr, v, *t, panel.episodes.size() > 1 ? 0.3 : 0.9);
  for (const sim::Trajectory* t : panel.episodes) {
    if (t->frames.empty()) continue;
    for (std::size_t a = 1; a < t->frames.front().size(); ++a) draw_path(cr, v, *t, a, 0.15, 0.3, 0.85, alpha);
    draw_path(cr, v, *t, 0, 0.85, 0.1, 0.1, alpha);
    const Vec2& goal = t->frames.front()[0].goal;
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, v.px(goal) - 6, v.py(goal) - 6);
    cairo_line_to(cr, v.px(goal) + 6, v.py(goal) + 6);
    cairo_move_to(cr, v.px(goal) - 6, v.py(goal) + 6);
    cairo_line_to(cr, v.px(goal) + 6, v.py(goal) - 6);
    cairo_stroke(cr);
  }
  draw_scale_bar(cr, v, x0, y0, text_size);
  draw_title(cr, panel.title, x0, y0, text_size);
  cairo_restore(cr);
}

int clamp_columns(int columns, std::size_t panels) { return std::max(1, std::min(columns, int(panels))); }

Vec2 panel_origin(std::size_t index, int columns) {
  return {double(index % std::size_t(columns)) * kPanelWidthPx + 1,
          double(index / std::size_t(columns)) * kPanelHeightPx + 1};
}

}  // namespace

void write_trajectory_figure(const std::string& path, const std::vector<FigurePanel>& panels, int columns) {
  if (panels.empty()) throw Error(path + ": a figure needs at least one panel");
  columns = clamp_columns(columns, panels.size());
  const int rows = (int(panels.size()) + columns - 1) / columns;
  write_canvas(path, columns * kPanelWidthPx, rows * kPanelHeightPx, [&](cairo_t* cr) {
    // grey shows between the panels as a frame
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_paint(cr);
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const Vec2 o = panel_origin(i, columns);
      draw_panel(cr, panels[i], o.x(), o.y(), text_px(columns));
    }
  });
}

Vec2 trajectory_figure_pixel(const std::vector<FigurePanel>& panels, int columns, std::size_t index, const Vec2& p) {
  assert(index < panels.size());
  const Vec2 o = panel_origin(index, clamp_columns(columns, panels.size()));
  const View v = fit_view(panels[index], o.x(), o.y());
  return {v.px(p), v.py(p)};
}

}  // namespace socnav::eval
