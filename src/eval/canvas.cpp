#include "canvas.h"

#include <cairo-svg.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/eval/figures.h"

namespace socnav::eval {
namespace {

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void paint(cairo_surface_t* surface, const std::function<void(cairo_t*)>& draw) {
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  draw(cr);
  cairo_destroy(cr);
}

void check_status(const std::string& path, cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw Error(path + ": cannot write " + what + ": " + cairo_status_to_string(status));
}

}  // namespace

FigureFormat check_figure_path(const std::string& path) {
  if (ends_with(path, ".png") || ends_with(path, ".PNG")) return FigureFormat::Png;
  if (ends_with(path, ".svg") || ends_with(path, ".SVG")) return FigureFormat::Svg;
  throw Error(path + ": unknown figure format (the file name must end in .png or .svg)");
}

void write_canvas(const std::string& path, int width, int height, const std::function<void(cairo_t*)>& draw) {
  const FigureFormat format = check_figure_path(path);
  replace_file_atomically(path, [&](const std::string& tmp) {
    if (format == FigureFormat::Svg) {
      // the SVG surface streams to its file; finishing it completes the document
      const SurfacePtr surface(cairo_svg_surface_create(tmp.c_str(), width, height), &cairo_surface_destroy);
      paint(surface.get(), draw);
      cairo_surface_finish(surface.get());
      check_status(path, cairo_surface_status(surface.get()), "SVG");
      return;
    }
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), &cairo_surface_destroy);
    paint(surface.get(), draw);
    check_status(path, cairo_surface_write_to_png(surface.get(), tmp.c_str()), "PNG");
  });
}

double text_width(const std::string& s, double size) {
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), &cairo_surface_destroy);
  cairo_t* cr = cairo_create(surface.get());
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_destroy(cr);
  return e.x_advance;
}

void draw_text(cairo_t* cr, double x, double y, const std::string& s, double size, double align) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.width, y);
  cairo_show_text(cr, s.c_str());
}

std::vector<double> nice_ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = magnitude * (raw / magnitude < 1.5 ? 1.0 : raw / magnitude < 3.5 ? 2.0 : 5.0);
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

std::string tick_label(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 1e4 || (std::abs(v) < 1e-2 && v != 0) ? "%.0e" : "%g", v);
  return buf;
}

}  // namespace socnav::eval
