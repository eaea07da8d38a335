#include "socnav/eval/line_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "canvas.h"
#include "socnav/core/error.h"

namespace socnav::eval {
namespace {

constexpr double kPanelW = 560, kPanelH = 400, kLeft = 70, kRight = 20, kTop = 36, kBottom = 50;

struct Axes {
  double x0, x1, y0, y1;  // data range (y in log10 when log)
  bool log_y;
  double ox, oy;  // panel origin
  double px(double x) const { return ox + kLeft + (x - x0) / (x1 - x0) * (kPanelW - kLeft - kRight); }
  double py(double y) const {
    const double v = log_y ? std::log10(std::max(y, 1e-300)) : y;
    return oy + kPanelH - kBottom - (v - y0) / (y1 - y0) * (kPanelH - kTop - kBottom);
  }
};

Axes fit(const PlotPanel& p, double ox, double oy) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : p.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double sd = s.std.empty() ? 0.0 : s.std[i];
      double lo = s.mean[i] - sd, hi = s.mean[i] + sd;
      if (p.log_y) {
        if (s.mean[i] <= 0) continue;
        lo = std::log10(std::max(lo, s.mean[i] * 0.1));
        hi = std::log10(hi);
      }
      // a diverged loss (inf) or an unmeasured point (NaN) has no place on the axes
      if (!std::isfinite(s.x[i]) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, lo), y1 = std::max(y1, hi);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  return {x0, x1, y0 - pad, y1 + pad, p.log_y, ox, oy};
}

void draw_axes(cairo_t* cr, const PlotPanel& p, const Axes& a) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, a.ox + kLeft, a.oy + kTop, kPanelW - kLeft - kRight, kPanelH - kTop - kBottom);
  cairo_stroke(cr);
  // y ticks: decades on a log axis, five steps on a linear one
  std::vector<double> ticks;
  if (a.log_y) {
    ticks = log_axis_ticks(std::pow(10.0, a.y0), std::pow(10.0, a.y1));
  } else {
    ticks = nice_ticks(a.y0, a.y1);
  }
  for (const double t : ticks) {
    const double y = a.py(t);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, a.ox + kLeft, y);
    cairo_line_to(cr, a.ox + kPanelW - kRight, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, a.ox + kLeft - 6, y + 4, tick_label(t), 11, 1.0);
  }
  for (const double v : nice_ticks(a.x0, a.x1))
    draw_text(cr, a.px(v), a.oy + kPanelH - kBottom + 16, tick_label(v), 11, 0.5);
  draw_text(cr, a.ox + kPanelW / 2, a.oy + 22, p.title, 15, 0.5);
  draw_text(cr, a.ox + (kLeft + kPanelW - kRight) / 2, a.oy + kPanelH - 12, p.x_label, 12, 0.5);
  cairo_save(cr);
  cairo_translate(cr, a.ox + 16, a.oy + (kTop + kPanelH - kBottom) / 2);
  cairo_rotate(cr, -0.5 * 3.14159265358979323846);
  draw_text(cr, 0, 0, p.y_label, 12, 0.5);
  cairo_restore(cr);
}

void draw_series(cairo_t* cr, const Series& s, const Axes& a) {
  if (s.x.empty()) return;
  cairo_save(cr);
  cairo_rectangle(cr, a.ox + kLeft, a.oy + kTop, kPanelW - kLeft - kRight, kPanelH - kTop - kBottom);
  cairo_clip(cr);
  cairo_new_path(cr);
  if (!s.std.empty()) {
    // the +- one standard deviation band, clipped at a tenth of the mean on a log axis
    cairo_set_source_rgba(cr, s.r, s.g, s.b, 0.2);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      cairo_line_to(cr, a.px(s.x[i]), a.py(s.mean[i] + s.std[i]));
    }
    for (std::size_t i = s.x.size(); i-- > 0;) {
      const double lo = a.log_y ? std::max(s.mean[i] - s.std[i], s.mean[i] * 0.1) : s.mean[i] - s.std[i];
      cairo_line_to(cr, a.px(s.x[i]), a.py(lo));
    }
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, s.r, s.g, s.b);
  cairo_set_line_width(cr, 2.0);
  for (std::size_t i = 0; i < s.x.size(); ++i) cairo_line_to(cr, a.px(s.x[i]), a.py(s.mean[i]));
  cairo_stroke(cr);
  cairo_restore(cr);
}

}  // namespace

std::vector<double> log_axis_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi)) return ticks;
  for (const std::vector<double>& mantissas :
       {std::vector<double>{1, 2, 5}, std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    ticks.clear();
    for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi; decade *= 10) {
      for (const double m : mantissas) {
        const double t = m * decade;
        if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
      }
    }
    if (ticks.size() >= 3) break;
  }
  return ticks;
}

void write_line_plot(const std::string& path, const std::vector<PlotPanel>& panels, int columns) {
  if (panels.empty()) throw Error(path + ": a plot needs at least one panel");
  const std::size_t per_row = columns > 0 ? std::size_t(columns) : panels.size();
  const std::size_t panel_rows = (panels.size() + per_row - 1) / per_row;
  // legends below the panels, two entries a row, so that they never cover a curve
  constexpr double kRow = 17, kColumns = 2;
  std::size_t rows = 0;
  for (const PlotPanel& p : panels) rows = std::max(rows, (p.series.size() + 1) / std::size_t(kColumns));
  const double height = kPanelH + 8 + kRow * double(rows);
  write_canvas(path, int(kPanelW * double(std::min(per_row, panels.size()))), int(height * double(panel_rows)),
               [&](cairo_t* cr) {
                 for (std::size_t i = 0; i < panels.size(); ++i) {
                   const Axes a = fit(panels[i], double(i % per_row) * kPanelW, double(i / per_row) * height);
                   draw_axes(cr, panels[i], a);
                   for (const Series& s : panels[i].series) draw_series(cr, s, a);
                   const double column_w = (kPanelW - kLeft - kRight) / kColumns;
                   for (std::size_t k = 0; k < panels[i].series.size(); ++k) {
                     const Series& s = panels[i].series[k];
                     const double x = a.ox + kLeft + column_w * double(k % std::size_t(kColumns));
                     const double y = a.oy + kPanelH + 4 + kRow * double(k / std::size_t(kColumns));
                     cairo_set_source_rgb(cr, s.r, s.g, s.b);
                     cairo_rectangle(cr, x, y - 9, 18, 10);
                     cairo_fill(cr);
                     cairo_set_source_rgb(cr, 0, 0, 0);
                     draw_text(cr, x + 24, y, s.name, 12);
                   }
                 }
               });
}

}  // namespace socnav::eval
