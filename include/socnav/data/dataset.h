#pragma once
/// @file
/// The expert data set: state-action pairs in one HDF5 file (layout in docs/formats.md).
/// Writing goes to a temporary file that is renamed on `finish()`; an interrupted write
/// leaves a `.partial` file that `DatasetWriter::resume` continues without losing or
/// duplicating pairs. Reading validates names, shapes, dtypes and the format version
/// and throws `socnav::Error` naming the file and what is wrong.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace socnav::data {

/// Whose camera recorded a frame.
enum class Perspective : std::int32_t { Robot = 0, Pedestrian = 1 };
/// Held-out evaluation pairs are assigned by episode, never by frame.
enum class Split : std::int32_t { Train = 0, Eval = 1 };

/// One state-action pair. Vectors are in the recording agent's frame (x forward, y
/// left) unless noted.
struct Sample {
  /// H x W z-depth in metres, row-major, row 0 at the top of the image.
  std::vector<float> depth;
  /// H x W x 3 RGB, row-major, interleaved.
  std::vector<std::uint8_t> rgb;
  /// Unit vector to the agent's target.
  std::array<float, 2> desired_force{};
  /// Social force from the pedestrians the camera can see.
  std::array<float, 2> social_force{};
  /// The expert's command: planar velocity divided by the platform's top speed.
  std::array<float, 2> action{};
  /// The agent's current velocity, m/s.
  std::array<float, 2> velocity{};
  /// World-frame position (m) and heading (rad), for plotting.
  std::array<float, 2> position{};
  float heading = 0.0f;
  std::int32_t scenario = 0;
  std::int32_t episode = 0;
  std::int32_t step = 0;
  Perspective perspective = Perspective::Robot;
  Split split = Split::Train;
};

/// Free-form provenance stored as string attributes of the file (configuration,
/// seeds, software version, ...).
using Attributes = std::map<std::string, std::string>;
/// (key, stored value, given value) -> "" when they are equivalent, else what differs.
using AttributeCheck = std::function<std::string(const std::string&, const std::string&, const std::string&)>;

/// The platform file a data set was recorded with (its "platform.NAME" attribute, which
/// collect writes), or "" when it names none or several.
std::string recorded_platform(const Attributes& attributes);

/// The far limit of the camera in a data set's "sensor_config" attribute (where its depth
/// saturates), or 0 when it names none; `path` names the file in an error.
double recorded_far_m(const Attributes& attributes, const std::string& path);

struct DatasetShape {
  int height = 0;
  int width = 0;
};

/// The current layout version; readers reject other versions.
constexpr int kFormatVersion = 1;

class DatasetWriter {
 public:
  /// Starts a new data set at `path` (written to `path + ".partial"` until `finish`).
  /// Throws if `shape` is not positive.
  DatasetWriter(const std::string& path, DatasetShape shape, const Attributes& attributes);

  /// Reopens the `.partial` file of an interrupted write. Pairs of an episode that was
  /// not completed with `end_episode` are dropped, so the caller restarts that episode.
  /// Throws if there is no partial file or its shape or attributes differ from the given.
  /// `equivalent`, when given, decides whether a stored and a given attribute mean the
  /// same (returning "" when they do, else what differs); by default texts must be equal.
  static DatasetWriter resume(const std::string& path, DatasetShape shape, const Attributes& attributes,
                              const AttributeCheck& equivalent = {});

  ~DatasetWriter();
  DatasetWriter(DatasetWriter&&) noexcept;
  DatasetWriter& operator=(DatasetWriter&&) noexcept;

  /// Appends one pair (buffered); throws if its image sizes do not match the shape.
  void append(const Sample& sample);
  /// Marks every pair appended so far as complete and flushes them to disk.
  void end_episode();
  /// Pairs in completed episodes.
  std::int64_t committed() const;
  /// Ids of completed episodes, in the order written (for resuming).
  const std::vector<std::int32_t>& completed_episodes() const;

  /// Writes final attributes and `complete` = "true", closes and renames the partial
  /// file to `path`.
  void finish(const Attributes& final_attributes = {});

 private:
  struct Impl;
  explicit DatasetWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

class DatasetReader {
 public:
  /// Opens and validates a data set; throws socnav::Error on a missing, truncated,
  /// foreign or mismatched file.
  explicit DatasetReader(const std::string& path);
  ~DatasetReader();
  DatasetReader(DatasetReader&&) noexcept;
  DatasetReader& operator=(DatasetReader&&) noexcept;

  std::int64_t size() const;
  DatasetShape shape() const;
  const Attributes& attributes() const;
  /// The scenarios the `scenario` column indexes, in order; empty where the file names none.
  std::vector<std::string> scenario_names() const;
  /// True when the collection that wrote the file finished; a `.partial` file of an
  /// interrupted collection reads fine but holds only the episodes done so far.
  bool complete() const;

  /// Reads pair `index` into `out` (reusing its buffers).
  void read(std::int64_t index, Sample& out) const;
  /// Reads the pairs [first, first + count) into `out` (resized to count).
  void read_range(std::int64_t first, std::int64_t count, std::vector<Sample>& out) const;

  /// The small columns of every pair, without images (for splits, statistics, info).
  struct Columns {
    std::vector<std::int32_t> scenario, episode, step, perspective, split;
    std::vector<std::array<float, 2>> desired_force, social_force, action, velocity, position;
    std::vector<float> heading;
  };
  Columns columns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::data
