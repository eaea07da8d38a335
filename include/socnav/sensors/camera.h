#pragma once
/// @file
/// A pinhole depth (and RGB) camera by ray casting. Depth is z-depth along the optical
/// axis in metres, float32, what depth cameras report; a pixel with no return (nothing
/// hit, nearer than `near_m` or farther than `far_m`) reads 0, as a RealSense does after
/// conversion to metres. Row 0 is the top of the image, column 0 its left.

#include <cstdint>
#include <string>
#include <vector>

#include "socnav/core/config.h"
#include "socnav/core/rng.h"
#include "socnav/sensors/scene.h"
#include "socnav/sim/config.h"

namespace socnav::sensors {

/// The value of a pixel with no return.
constexpr float kNoReturn = 0.0f;

/// Optional imperfections of a real stereo depth camera (off in the paper preset).
struct DepthNoise {
  bool enabled = false;
  /// Gaussian noise sigma = sigma_base_m + sigma_per_m2 * depth^2.
  double sigma_base_m = 0.001;
  double sigma_per_m2 = 0.0025;
  /// Fraction of valid pixels that read "no return" (stereo holes).
  double dropout_probability = 0.02;
  /// Depth rounded to this step (1 mm like a 16-bit millimetre image); 0 keeps floats.
  double quantisation_m = 0.001;
};

struct CameraConfig {
  /// The default keeps the 400 x 250 aspect ratio of the real robot's crop.
  int width_px = 80;
  int height_px = 50;
  /// Horizontal; the vertical field of view follows from the aspect ratio.
  double hfov_deg = 70.0;
  double near_m = 0.05;
  double far_m = 3.5;
  DepthNoise noise;

  /// Throws socnav::Error naming the bad key.
  void validate() const;
};

/// Where the camera is: optical centre in the world, looking along `yaw` (rad) and tilted
/// down by `pitch` (rad); it does not see primitives owned by `owner`.
struct CameraPose {
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;
  double pitch = 0.0;
  int owner = -1;
};

/// The pose of a camera mounted on `agent`.
CameraPose mounted_pose(const sim::AgentState& agent, const sim::CameraMount& mount);

class DepthCamera {
 public:
  /// Throws socnav::Error on a bad config (zero size, field of view outside (0, 180)).
  explicit DepthCamera(const CameraConfig& config);

  const CameraConfig& config() const { return config_; }
  int width() const { return config_.width_px; }
  int height() const { return config_.height_px; }
  /// Vertical field of view implied by the aspect ratio, degrees.
  double vfov_deg() const;
  /// Focal length in pixels.
  double focal_px() const { return focal_px_; }

  /// Renders z-depth into `depth` (W * H, resized only when its size is wrong) and, when
  /// `rgb` is given, Lambert-shaded colour (W * H * 3). With noise enabled in the config,
  /// `noise_rng` must be given and draws the noise.
  void render(const Scene& scene, const CameraPose& pose, std::vector<float>& depth,
              std::vector<std::uint8_t>* rgb = nullptr, Rng* noise_rng = nullptr);

 private:
  template <bool kShade>
  void cast(const Scene& scene, const CameraPose& pose);
  void apply_noise(std::vector<float>& depth, Rng& rng) const;

  CameraConfig config_;
  double focal_px_;
  // per pixel, constant: unit ray direction in the camera frame (x forward, y left, z up)
  // and its forward component, which turns a distance along the ray into z-depth
  std::vector<float> ray_x_, ray_y_, ray_z_;
  // per frame scratch, sized once
  std::vector<float> zbuffer_;
  std::vector<std::int32_t> hit_;
  std::vector<float> normal_;
};

/// Camera and noise settings from a YAML file (see configs/sensors/paper.yaml).
CameraConfig parse_camera_config(const ConfigNode& node);

/// Everything the sensors need from configs/sensors/*.yaml.
struct SensorConfig {
  CameraConfig camera;
  SceneStyle style;
  /// Where cameras sit on pedestrians (for data collected from their perspective).
  sim::CameraMount pedestrian_mount;
};
SensorConfig load_sensor_config(const std::string& path);
/// The same from a parsed file (a sensor config another file carries as text).
SensorConfig parse_sensor_config(const ConfigNode& root);

/// The first camera setting in which `a` and `b` differ ("hfov_deg 87 and 70"), or "":
/// what a policy trained on one camera and run on the other would not be told. Without
/// `include_noise`, only what the frame shows (size, field of view, depth range).
std::string camera_difference(const CameraConfig& a, const CameraConfig& b, bool include_noise = true);

}  // namespace socnav::sensors
