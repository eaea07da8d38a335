#pragma once
/// @file
/// What the Cairo figures share (private to eval): writing a drawing as PNG or SVG by the
/// file's extension, text placement and round axis ticks.

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

namespace socnav::eval {

/// Draws with `draw` on a `width` x `height` pixel canvas with a white background and
/// writes it atomically as PNG or SVG (chosen by `path`'s extension; see
/// check_figure_path).
void write_canvas(const std::string& path, int width, int height, const std::function<void(cairo_t*)>& draw);

/// How wide `s` is drawn at `size`, in pixels, in the canvases' font: to size a canvas
/// before drawing on it.
double text_width(const std::string& s, double size);

/// Shows `s` with its left edge (align 0), centre (0.5) or right edge (1) at x, baseline y.
void draw_text(cairo_t* cr, double x, double y, const std::string& s, double size, double align = 0.0);

/// About five round tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi);

/// "%g", or "%.0e" for very large or small magnitudes.
std::string tick_label(double v);

}  // namespace socnav::eval
