#pragma once
/// @file
/// A real depth camera's frame turned into what the simulator's camera renders: float32
/// z-depth in metres, row 0 at the top, 0 = no return, at the network's input size.
///
/// Field of view convention: the network was trained on an 80 x 50 camera with a 70 degree
/// horizontal field of view. The crop (the paper's 400 x 250, centred) must cover that same
/// field of view on the real camera: its width in pixels is 2 * fx * tan(35 deg) for the
/// camera's focal length fx (`crop_width_for_fov`). A camera whose full 640 x 480 image has
/// fx = 285.7 px (a 96.5 degree horizontal field of view) gives exactly 400 px; a narrower
/// lens needs a wider crop (and the same 8 : 5 shape), or the network sees people larger and
/// nearer the edge than it learned.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "socnav/sensors/camera.h"

namespace socnav::deploy {

/// How a driver encodes depth (ROS `sensor_msgs/Image` encodings).
enum class DepthEncoding {
  Millimetres16,  ///< "16UC1": uint16 millimetres, 0 = no data
  Metres32,       ///< "32FC1": float32 metres, 0 or NaN = no data
};

/// "16UC1" or "32FC1" (also "mono16", which drivers use for 16UC1); throws socnav::Error
/// naming the encoding otherwise.
DepthEncoding parse_depth_encoding(const std::string& ros_encoding);

/// A frame as the driver delivers it; the caller owns the pixels.
struct DepthFrameView {
  const void* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  /// Bytes from one row to the next; 0 means tightly packed.
  std::size_t row_stride_bytes = 0;
  DepthEncoding encoding = DepthEncoding::Millimetres16;
  /// Multi-byte values in big-endian order (`sensor_msgs/Image.is_bigendian`).
  bool big_endian = false;
};

/// The region of the frame the network sees.
struct CropRegion {
  int width_px = 400;
  int height_px = 250;
  /// Top-left corner; -1 centres the crop along that axis.
  int x_px = -1;
  int y_px = -1;
};

struct DepthPreprocessorConfig {
  CropRegion crop;
  /// The network's input (the simulated camera's size).
  int output_width_px = 80;
  int output_height_px = 50;
  /// Valid depth, as the simulated camera's near_m and far_m: anything else reads 0.
  double near_m = 0.05;
  double far_m = 3.5;
  /// An output pixel is the mean of the valid pixels of its area (OpenCV's area
  /// interpolation over the valid ones); when fewer than this fraction of its area is
  /// valid it reads 0, as the simulator's centre ray would miss there. Averaging the 0s in
  /// instead would put phantom obstacles at half the distance of a surface's edge.
  double min_valid_fraction = 0.5;

  /// Throws socnav::Error naming the bad field.
  void validate() const;
};

/// Crop width (pixels) that covers `hfov_deg` on a camera of focal length `fx_px`.
int crop_width_for_fov(double fx_px, double hfov_deg);

/// The `width_px` x `height_px` camera (a real one, or its simulation) whose centred
/// `crop` covers what `network_camera` sees: the same focal length per crop pixel as the
/// network's camera has per pixel, times crop.width_px / network width. Throws
/// socnav::Error when the crop does not fit or has another aspect ratio than the network's input.
sensors::CameraConfig full_frame_camera(const sensors::CameraConfig& network_camera, int width_px, int height_px,
                                        const CropRegion& crop);

/// One per thread: it keeps its scratch buffers between frames.
class DepthPreprocessor {
 public:
  explicit DepthPreprocessor(const DepthPreprocessorConfig& config);
  ~DepthPreprocessor();
  DepthPreprocessor(DepthPreprocessor&&) noexcept;
  DepthPreprocessor& operator=(DepthPreprocessor&&) noexcept;

  const DepthPreprocessorConfig& config() const { return config_; }

  /// Crops, maps invalid pixels to 0, converts to metres and resizes into `out`
  /// (output_width_px * output_height_px, row-major). Returns the fraction of the crop's
  /// pixels that held a valid depth. Throws socnav::Error (one line) when the frame is
  /// smaller than the crop, has no pixels or a row stride shorter than a row.
  double process(const DepthFrameView& frame, std::vector<float>& out);

 private:
  struct Scratch;
  DepthPreprocessorConfig config_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace socnav::deploy
