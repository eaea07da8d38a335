#include "socnav/sensors/image_io.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

void write_png(const std::string& path, const cv::Mat& image) {
  replace_file_atomically(path, [&](const std::string& tmp) {
    // the temporary name has no .png extension, so encode explicitly
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".png", image, bytes)) throw Error(path + ": PNG encoding failed");
    write_file_atomically(tmp, std::string(bytes.begin(), bytes.end()));
  });
}

}  // namespace

void write_depth_png(const std::string& path, const std::vector<float>& depth_m, int width, int height) {
  check_size(path, depth_m.size(), width, height, 1);
  cv::Mat mm(height, width, CV_16UC1);
  for (int i = 0; i < width * height; ++i) {
    mm.at<std::uint16_t>(i / width, i % width) =
        std::uint16_t(std::clamp(std::lround(double(depth_m[i]) * 1000.0), 0L, 65535L));
  }
  write_png(path, mm);
}

void write_depth_vis_png(const std::string& path, const std::vector<float>& depth_m, int width, int height,
                         double far_m) {
  check_size(path, depth_m.size(), width, height, 1);
  cv::Mat grey(height, width, CV_8UC1);
  for (int i = 0; i < width * height; ++i) {
    grey.at<std::uint8_t>(i / width, i % width) =
        std::uint8_t(std::clamp(std::lround(255.0 * (1.0 - depth_m[i] / far_m)), 0L, 255L));
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  for (int i = 0; i < width * height; ++i) {
    if (depth_m[i] <= 0.0f) colour.at<cv::Vec3b>(i / width, i % width) = cv::Vec3b(0, 0, 0);
  }
  write_png(path, colour);
}

void write_rgb_png(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height) {
  check_size(path, rgb.size(), width, height, 3);
  cv::Mat image(height, width, CV_8UC3);
  for (int i = 0; i < width * height; ++i) {
    // OpenCV stores BGR
    image.at<cv::Vec3b>(i / width, i % width) = cv::Vec3b(rgb[3 * i + 2], rgb[3 * i + 1], rgb[3 * i]);
  }
  write_png(path, image);
}

}  // namespace socnav::sensors
