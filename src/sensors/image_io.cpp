#include "socnav/sensors/image_io.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav::sensors {
namespace {

void check_size(const std::string& path, std::size_t have, int width, int height, int channels) {
  if (width <= 0 || height <= 0 || have != std::size_t(width) * height * channels) {
    throw Error(path + ": image buffer of " + std::to_string(have) + " values does not match " + std::to_string(width) +
                " x " + std::to_string(height) + " x " + std::to_string(channels));
  }
}

/// Writes rows of big-endian samples (`bit_depth` 8 or 16) with libpng: libpng alone, not
/// OpenCV's imgcodecs, whose GDAL and database dependencies cost every start of socnav 0.2 s.
void write_png(const std::string& path, const std::vector<std::uint8_t>& bytes, int width, int height, int colour_type,
               int bit_depth) {
  replace_file_atomically(path, [&](const std::string& tmp) {
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(tmp.c_str(), "wb"), &std::fclose);
    if (!file) throw Error(path + ": cannot open for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
      png_destroy_write_struct(&png, nullptr);
      throw Error(path + ": PNG encoder out of memory");
    }
    // libpng reports errors by longjmp; nothing with a destructor lives between here and the end
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      throw Error(path + ": PNG encoding failed (disk full?)");
    }
    png_init_io(png, file.get());
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bit_depth, colour_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    const std::size_t row_bytes = bytes.size() / std::size_t(height);
    for (int v = 0; v < height; ++v) png_write_row(png, bytes.data() + std::size_t(v) * row_bytes);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(file.get()) != 0) throw Error(path + ": write failed (disk full or no permission?)");
  });
}

/// The Turbo colour map (Mikhailov 2019) by its published polynomial fit, t in [0, 1].
std::array<std::uint8_t, 3> turbo(double t) {
  auto channel = [t](double c0, double c1, double c2, double c3, double c4, double c5) {
    const double v = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
    return std::uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  };
  return {channel(0.13572138, 4.61539260, -42.66032258, 132.13108234, -152.94239396, 59.28637943),
          channel(0.09140261, 2.19418839, 4.84296658, -14.18503333, 4.27729857, 2.82956604),
          channel(0.10667330, 12.64194608, -60.58204836, 110.36276771, -89.90310912, 27.34824973)};
}

}  // namespace

std::array<std::uint8_t, 3> depth_colour(float depth_m, double far_m) {
  if (!(depth_m > 0.0f)) return {0, 0, 0};
  return turbo(std::clamp(1.0 - depth_m / far_m, 0.0, 1.0));
}

void write_depth_png(const std::string& path, const std::vector<float>& depth_m, int width, int height) {
  check_size(path, depth_m.size(), width, height, 1);
  std::vector<std::uint8_t> bytes(2 * depth_m.size());
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const auto mm = std::uint16_t(std::clamp(std::lround(double(depth_m[i]) * 1000.0), 0L, 65535L));
    bytes[2 * i] = std::uint8_t(mm >> 8);  // PNG is big-endian
    bytes[2 * i + 1] = std::uint8_t(mm & 0xff);
  }
  write_png(path, bytes, width, height, PNG_COLOR_TYPE_GRAY, 16);
}

void write_depth_vis_png(const std::string& path, const std::vector<float>& depth_m, int width, int height,
                         double far_m) {
  check_size(path, depth_m.size(), width, height, 1);
  std::vector<std::uint8_t> bytes(3 * depth_m.size(), 0);
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const std::array<std::uint8_t, 3> c = depth_colour(depth_m[i], far_m);
    std::copy(c.begin(), c.end(), bytes.begin() + long(3 * i));
  }
  write_png(path, bytes, width, height, PNG_COLOR_TYPE_RGB, 8);
}

void write_rgb_png(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height) {
  check_size(path, rgb.size(), width, height, 3);
  write_png(path, rgb, width, height, PNG_COLOR_TYPE_RGB, 8);
}

}  // namespace socnav::sensors
