#pragma once
/// @file
/// Depth and colour images as PNG files (libpng), written atomically.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace socnav::sensors {

/// 16-bit PNG in millimetres (0 = no return), the usual depth-camera file format.
void write_depth_png(const std::string& path, const std::vector<float>& depth_m, int width, int height);

/// The colour people see a depth in (`write_depth_vis_png`, the viewer's frames): near is
/// warm, far is cool (turbo), no return (0 or less) is black.
std::array<std::uint8_t, 3> depth_colour(float depth_m, double far_m);

/// 8-bit colour-mapped PNG for people to look at, in `depth_colour`.
void write_depth_vis_png(const std::string& path, const std::vector<float>& depth_m, int width, int height,
                         double far_m);

/// 8-bit RGB PNG from interleaved RGB bytes.
void write_rgb_png(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace socnav::sensors
