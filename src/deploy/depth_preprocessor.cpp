#include "socnav/deploy/depth_preprocessor.h"

#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "socnav/core/error.h"

namespace socnav::deploy {

DepthEncoding parse_depth_encoding(const std::string& ros_encoding) {
  if (ros_encoding == "16UC1" || ros_encoding == "mono16") return DepthEncoding::Millimetres16;
  if (ros_encoding == "32FC1") return DepthEncoding::Metres32;
  throw Error("depth encoding '" + ros_encoding + "' is not one of 16UC1 (millimetres), 32FC1 (metres)");
}

void DepthPreprocessorConfig::validate() const {
  const auto fail = [](const std::string& what) { throw Error("depth preprocessing: " + what); };
  if (crop.width_px < 1 || crop.height_px < 1) fail("crop.width_px and crop.height_px must be at least 1");
  if (crop.x_px < -1 || crop.y_px < -1) fail("crop.x_px and crop.y_px must be -1 (centred) or at least 0");
  if (output_width_px < 1 || output_height_px < 1) fail("output_width_px and output_height_px must be at least 1");
  if (output_width_px > crop.width_px || output_height_px > crop.height_px) {
    fail("the crop (" + std::to_string(crop.width_px) + " x " + std::to_string(crop.height_px) +
         ") is smaller than the network's input (" + std::to_string(output_width_px) + " x " +
         std::to_string(output_height_px) + ")");
  }
  if (!(near_m >= 0.0 && near_m < far_m)) fail("near_m must be at least 0 and below far_m");
  if (!(min_valid_fraction > 0.0 && min_valid_fraction <= 1.0)) fail("min_valid_fraction must be in (0, 1]");
}

int crop_width_for_fov(double fx_px, double hfov_deg) {
  return int(std::lround(2.0 * fx_px * std::tan(hfov_deg * M_PI / 360.0)));
}

sensors::CameraConfig full_frame_camera(const sensors::CameraConfig& network_camera, int width_px, int height_px,
                                        const CropRegion& crop) {
  const std::string what = "a " + std::to_string(crop.width_px) + " x " + std::to_string(crop.height_px) + " crop";
  if (crop.width_px > width_px || crop.height_px > height_px) {
    throw Error(what + " does not fit a " + std::to_string(width_px) + " x " + std::to_string(height_px) + " image");
  }
  if (crop.width_px * network_camera.height_px != crop.height_px * network_camera.width_px) {
    throw Error(what + " has another aspect ratio than the network's " + std::to_string(network_camera.width_px) +
                " x " + std::to_string(network_camera.height_px) + " input");
  }
  const double fx_px = 0.5 * crop.width_px / std::tan(network_camera.hfov_deg * M_PI / 360.0);
  sensors::CameraConfig c = network_camera;
  c.width_px = width_px;
  c.height_px = height_px;
  c.hfov_deg = 2.0 * std::atan(0.5 * width_px / fx_px) * 180.0 / M_PI;
  return c;
}

struct DepthPreprocessor::Scratch {
  cv::Mat depth_m, valid;          // the crop: metres (0 where invalid) and 1 / 0
  cv::Mat depth_sum, valid_share;  // area averages at the output size
};

DepthPreprocessor::DepthPreprocessor(const DepthPreprocessorConfig& config)
    : config_(config), scratch_(std::make_unique<Scratch>()) {
  config_.validate();
  const int w = config_.crop.width_px, h = config_.crop.height_px;
  scratch_->depth_m.create(h, w, CV_32F);
  scratch_->valid.create(h, w, CV_32F);
}

DepthPreprocessor::~DepthPreprocessor() = default;
DepthPreprocessor::DepthPreprocessor(DepthPreprocessor&&) noexcept = default;
DepthPreprocessor& DepthPreprocessor::operator=(DepthPreprocessor&&) noexcept = default;

namespace {

template <typename T>
T read_pixel(const std::uint8_t* p, bool swap) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

/// The crop in metres with 0 for every invalid pixel, and its validity mask; returns the
/// count of valid pixels.
template <typename T>
std::size_t convert_crop(const DepthFrameView& f, std::size_t stride, int x0, int y0, float to_metres, float near_m,
                         float far_m, cv::Mat& depth_m, cv::Mat& valid) {
  constexpr bool kHostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  const bool swap = f.big_endian == kHostLittle;
  std::size_t count = 0;
  for (int v = 0; v < depth_m.rows; ++v) {
    const auto* row = static_cast<const std::uint8_t*>(f.data) + std::size_t(y0 + v) * stride + std::size_t(x0) * sizeof(T);
    float* d = depth_m.ptr<float>(v);
    float* m = valid.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z = float(read_pixel<T>(row + std::size_t(u) * sizeof(T), swap)) * to_metres;
      // NaN and inf fail both comparisons
      const bool ok = z >= near_m && z <= far_m && z > 0.0f;
      d[u] = ok ? z : 0.0f;
      m[u] = ok ? 1.0f : 0.0f;
      count += ok;
    }
  }
  return count;
}

}  // namespace

double DepthPreprocessor::process(const DepthFrameView& frame, std::vector<float>& out) {
  const CropRegion& c = config_.crop;
  const std::string size = std::to_string(frame.width_px) + " x " + std::to_string(frame.height_px);
  if (frame.data == nullptr || frame.width_px < 1 || frame.height_px < 1) {
    throw Error("depth frame " + size + " has no pixels");
  }
  const std::size_t bytes_per_pixel = frame.encoding == DepthEncoding::Millimetres16 ? 2 : 4;
  const std::size_t row_bytes = std::size_t(frame.width_px) * bytes_per_pixel;
  const std::size_t stride = frame.row_stride_bytes == 0 ? row_bytes : frame.row_stride_bytes;
  if (stride < row_bytes) {
    throw Error("depth frame " + size + ": row stride " + std::to_string(stride) + " bytes is shorter than a row (" +
                std::to_string(row_bytes) + ")");
  }
  const int x0 = c.x_px < 0 ? (frame.width_px - c.width_px) / 2 : c.x_px;
  const int y0 = c.y_px < 0 ? (frame.height_px - c.height_px) / 2 : c.y_px;
  if (x0 < 0 || y0 < 0 || x0 + c.width_px > frame.width_px || y0 + c.height_px > frame.height_px) {
    throw Error("depth frame " + size + " does not hold the crop " + std::to_string(c.width_px) + " x " +
                std::to_string(c.height_px) + " at (" + std::to_string(x0) + ", " + std::to_string(y0) + ")");
  }

  Scratch& s = *scratch_;
  const auto near_m = float(config_.near_m), far_m = float(config_.far_m);
  const std::size_t valid =
      frame.encoding == DepthEncoding::Millimetres16
          ? convert_crop<std::uint16_t>(frame, stride, x0, y0, 0.001f, near_m, far_m, s.depth_m, s.valid)
          : convert_crop<float>(frame, stride, x0, y0, 1.0f, near_m, far_m, s.depth_m, s.valid);

  // area averages of depth and of validity; their ratio is the mean over valid pixels
  const cv::Size size_out(config_.output_width_px, config_.output_height_px);
  cv::resize(s.depth_m, s.depth_sum, size_out, 0.0, 0.0, cv::INTER_AREA);
  cv::resize(s.valid, s.valid_share, size_out, 0.0, 0.0, cv::INTER_AREA);
  out.resize(std::size_t(size_out.area()));
  const auto min_share = float(config_.min_valid_fraction) - 1e-6f;
  for (int v = 0; v < size_out.height; ++v) {
    const float* sum = s.depth_sum.ptr<float>(v);
    const float* share = s.valid_share.ptr<float>(v);
    float* o = out.data() + std::size_t(v) * size_out.width;
    for (int u = 0; u < size_out.width; ++u) o[u] = share[u] >= min_share ? sum[u] / share[u] : 0.0f;
  }
  return double(valid) / (double(c.width_px) * c.height_px);
}

}  // namespace socnav::deploy
