#include "socnav/eval/trajectory_figure.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav::eval {
namespace {

constexpr int kPanelWidthPx = 520;
constexpr int kPanelHeightPx = 400;
constexpr int kTitlePx = 28;

struct Bounds {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
  void add(const Vec2& p) {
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

void draw_path(cairo_t* cr, const View& v, const sim::Trajectory& t, std::size_t agent, double r, double g, double b,
               double alpha) {
  const std::size_t n = t.frames.size();
  if (n < 2) return;
  cairo_set_source_rgba(cr, r, g, b, alpha);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 1; k < n; ++k) {
    // thickness grows with time, as in the paper's figure
    cairo_set_line_width(cr, 1.0 + 5.0 * double(k) / double(n - 1));
    const Vec2& p0 = t.frames[k - 1][agent].position;
    const Vec2& p1 = t.frames[k][agent].position;
    cairo_move_to(cr, v.px(p0), v.py(p0));
    cairo_line_to(cr, v.px(p1), v.py(p1));
    cairo_stroke(cr);
  }
  // the final footprint, to scale
  const auto& last = t.frames.back()[agent];
  cairo_set_line_width(cr, 1.5);
  cairo_arc(cr, v.px(last.position), v.py(last.position), v.scale * last.radius_m, 0, 2 * kPi);
  cairo_stroke(cr);
}

void draw_panel(cairo_t* cr, const FigurePanel& panel, double x0, double y0) {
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
  // a one-metre scale bar
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x0 + 12, y0 + kPanelHeightPx - 12);
  cairo_line_to(cr, x0 + 12 + v.scale, y0 + kPanelHeightPx - 12);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, x0 + 16 + v.scale, y0 + kPanelHeightPx - 8);
  cairo_show_text(cr, "1 m");
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, x0 + 10, y0 + 20);
  cairo_show_text(cr, panel.title.c_str());
  cairo_restore(cr);
}

}  // namespace

void write_trajectory_figure(const std::string& path, const std::vector<FigurePanel>& panels, int columns) {
  if (panels.empty()) throw Error(path + ": a figure needs at least one panel");
  columns = std::max(1, std::min(columns, int(panels.size())));
  const int rows = (int(panels.size()) + columns - 1) / columns;
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, columns * kPanelWidthPx, rows * kPanelHeightPx);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_paint(cr);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const double x0 = double(i % columns) * kPanelWidthPx, y0 = double(i / columns) * kPanelHeightPx;
    draw_panel(cr, panels[i], x0 + 1, y0 + 1);
  }
  cairo_destroy(cr);
  replace_file_atomically(path, [&](const std::string& tmp) {
    const cairo_status_t status = cairo_surface_write_to_png(surface, tmp.c_str());
    if (status != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface);
      throw Error(path + ": cannot write PNG: " + cairo_status_to_string(status));
    }
  });
  cairo_surface_destroy(surface);
}

}  // namespace socnav::eval
