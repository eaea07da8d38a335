// Reading the expert data set (layout at the top of dataset_writer.cpp). Every HDF5
// exception becomes a one-line socnav::Error naming the file; HDF5's own error printing
// is off. A reader is not for concurrent use: it keeps one scratch buffer for batches.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "layout.h"
#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/data/dataset.h"

namespace socnav::data {

using namespace detail;

/// Depth no camera of socnav reports (its far limit is at most 1000 m), for files that do
/// not say their sensor config.
constexpr float kMaxDepthM = 1000.0f;

struct DatasetReader::Impl {
  std::string path;
  // declared before the datasets, so they are closed first
  H5::H5File file;
  std::array<H5::DataSet, kColumnCount> datasets;
  DatasetShape shape;
  Attributes attributes;
  std::int64_t size = 0;
  // one contiguous batch of one column; kept so batches do not allocate
  mutable std::vector<unsigned char> scratch;

  ~Impl() {
    try {
      for (H5::DataSet& ds : datasets) ds.close();
      file.close();
    } catch (...) {
      // nothing to save in a read-only file
    }
  }

  /// The camera's far limit, from the sensor config the file was recorded with: no depth
  /// read from the file may be beyond it.
  float far_m = kMaxDepthM;

  void check_range(std::int64_t first, std::int64_t count) const;
  /// Every depth of pair `index` is finite and within [0, far_m].
  void check_depth(std::int64_t index, const std::vector<float>& depth) const;
  /// Rows [first, first + count) of `column` into `out`, in one hyperslab read.
  void read_rows(Column column, std::int64_t first, std::int64_t count, void* out) const;
};

namespace {

std::string pair_text(std::size_t i, const char* column) { return "pair " + std::to_string(i) + ": " + column; }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

/// The `scenario_names` attribute's names (a comma-separated list), or none.
std::vector<std::string> scenario_names_in(const Attributes& attributes) {
  std::vector<std::string> names;
  const auto it = attributes.find("scenario_names");
  if (it == attributes.end()) return names;
  std::stringstream list(it->second);
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  return names;
}

/// The small columns, value by value: finite vectors within physical bounds, indices
/// within their tables. No count or allocation anywhere is sized from a value unchecked.
void check_columns(const DatasetReader::Columns& c, const Attributes& attributes, const std::string& path) {
  const std::int64_t named = std::int64_t(scenario_names_in(attributes).size());
  const std::int64_t scenarios = named > 0 ? named : 10000;
  const auto vectors = [&](const std::vector<std::array<float, 2>>& v, const char* column, float bound,
                           const char* what) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (const float x : v[i]) {
        if (!(std::abs(x) <= bound)) {
          fail(path, pair_text(i, column) + " (" + number(v[i][0]) + ", " + number(v[i][1]) +
                         ") is not finite or beyond +-" + number(bound) + " (" + what + ")");
        }
      }
    }
  };
  vectors(c.desired_force, "desired_force", 1.001f, "a unit vector");
  vectors(c.social_force, "social_force", 1e4f, "a force");
  vectors(c.action, "action", 10.0f, "a velocity over the top speed");
  vectors(c.velocity, "velocity", 100.0f, "m/s");
  vectors(c.position, "position", 1e6f, "m");
  const auto index = [&](const std::vector<std::int32_t>& v, const char* column, std::int64_t end,
                         const std::string& what) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0 || v[i] >= end) fail(path, pair_text(i, column) + " " + std::to_string(v[i]) + " is not " + what);
    }
  };
  index(c.scenario, "scenario", scenarios, "an index of its " + std::to_string(scenarios) + " scenario names");
  index(c.episode, "episode", std::numeric_limits<std::int32_t>::max(), "an episode number");
  index(c.step, "step", std::numeric_limits<std::int32_t>::max(), "a step number");
  index(c.perspective, "perspective", 2, "0 (robot) or 1 (pedestrian)");
  index(c.split, "split", 2, "0 (train) or 1 (eval)");
  for (std::size_t i = 0; i < c.heading.size(); ++i) {
    if (!std::isfinite(c.heading[i])) fail(path, pair_text(i, "heading") + " is not finite");
  }
}

}  // namespace

void DatasetReader::Impl::check_depth(std::int64_t index, const std::vector<float>& depth) const {
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (!(depth[k] >= 0.0f && depth[k] <= far_m)) {
      fail(path, pair_text(std::size_t(index), "depth") + " pixel " + std::to_string(k) + " = " +
                     number(depth[k]) + " m is not finite or outside [0, " + number(far_m) + "] (the camera's range)");
    }
  }
}

void DatasetReader::Impl::check_range(std::int64_t first, std::int64_t count) const {
  if (first < 0 || count < 0 || first > size - count) {
    fail(path, "pairs [" + std::to_string(first) + ", " + std::to_string(first + count) +
                   ") are outside the data set's [0, " + std::to_string(size) + ")");
  }
}

void DatasetReader::Impl::read_rows(Column column, std::int64_t first, std::int64_t count, void* out) const {
  if (count == 0) return;
  try {
    detail::read_rows(datasets[column], column, shape, hsize_t(first), hsize_t(count), out);
  } catch (const H5::Exception&) {
    fail(path, "cannot read pairs [" + std::to_string(first) + ", " + std::to_string(first + count) + ") of '" +
                   kColumns[column].name + "': the file is truncated or corrupt" + hdf5_detail());
  }
}

DatasetReader::DatasetReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  H5::Exception::dontPrint();
  m.file = open_file(path, H5F_ACC_RDONLY);
  try {
    FileInfo info = validate(m.file, path);
    m.datasets = info.datasets;
    m.shape = info.shape;
    m.attributes = std::move(info.attributes);
    m.size = info.rows[kDepth];
    for (int c = 1; c < kColumnCount; ++c) {
      if (info.rows[c] != m.size) {
        fail(path, "dataset '" + std::string(kColumns[c].name) + "' has " + std::to_string(info.rows[c]) +
                       " pairs but 'depth' has " + std::to_string(m.size));
      }
    }
    if (info.committed && *info.committed != m.size) {
      fail(path, "the datasets have " + std::to_string(m.size) + " pairs but 'committed' says " +
                     std::to_string(*info.committed) + " (an unfinished write?)");
    }
  } catch (const H5::Exception&) {
    fail(path, "cannot read the file's structure: it is truncated or corrupt" + hdf5_detail());
  }
  if (const double far = recorded_far_m(m.attributes, path); far > 0) m.far_m = float(far);
  check_columns(columns(), m.attributes, path);
}

DatasetReader::~DatasetReader() = default;
DatasetReader::DatasetReader(DatasetReader&&) noexcept = default;
DatasetReader& DatasetReader::operator=(DatasetReader&&) noexcept = default;

std::int64_t DatasetReader::size() const { return impl_->size; }
DatasetShape DatasetReader::shape() const { return impl_->shape; }
const Attributes& DatasetReader::attributes() const { return impl_->attributes; }

std::vector<std::string> DatasetReader::scenario_names() const { return scenario_names_in(impl_->attributes); }

bool DatasetReader::complete() const {
  const auto it = impl_->attributes.find("complete");
  return it != impl_->attributes.end() && it->second == "true";
}

void DatasetReader::read(std::int64_t index, Sample& out) const {
  assert(impl_ && "use of a moved-from DatasetReader");
  const Impl& m = *impl_;
  m.check_range(index, 1);
  size_images(out, m.shape);
  for (int c = 0; c < kColumnCount; ++c) m.read_rows(Column(c), index, 1, field(out, Column(c)));
  m.check_depth(index, out.depth);
}

void DatasetReader::read_range(std::int64_t first, std::int64_t count, std::vector<Sample>& out) const {
  assert(impl_ && "use of a moved-from DatasetReader");
  const Impl& m = *impl_;
  m.check_range(first, count);
  out.resize(std::size_t(count));
  for (Sample& s : out) size_images(s, m.shape);
  for (int c = 0; c < kColumnCount; ++c) {
    const std::size_t bytes = row_bytes(Column(c), m.shape);
    m.scratch.resize(std::size_t(count) * bytes);
    m.read_rows(Column(c), first, count, m.scratch.data());
    for (std::size_t i = 0; i < out.size(); ++i) std::memcpy(field(out[i], Column(c)), &m.scratch[i * bytes], bytes);
  }
  for (std::size_t i = 0; i < out.size(); ++i) m.check_depth(first + std::int64_t(i), out[i].depth);
}

DatasetReader::Columns DatasetReader::columns() const {
  assert(impl_ && "use of a moved-from DatasetReader");
  const Impl& m = *impl_;
  const auto n = std::size_t(m.size);
  Columns out;
  // each column straight into its vector, one read each
  const auto read_into = [&](Column column, auto& v) {
    v.resize(n);
    m.read_rows(column, 0, m.size, v.data());
  };
  read_into(kDesiredForce, out.desired_force);
  read_into(kSocialForce, out.social_force);
  read_into(kAction, out.action);
  read_into(kVelocity, out.velocity);
  read_into(kPosition, out.position);
  read_into(kHeading, out.heading);
  read_into(kScenario, out.scenario);
  read_into(kEpisode, out.episode);
  read_into(kStep, out.step);
  read_into(kPerspective, out.perspective);
  read_into(kSplit, out.split);
  return out;
}

double recorded_far_m(const Attributes& attributes, const std::string& path) {
  const auto it = attributes.find("sensor_config");
  if (it == attributes.end()) return 0.0;
  const ConfigNode sensors = ConfigNode::parse(it->second, path + " (its sensor_config attribute)");
  if (!sensors.has("camera") || !sensors.child("camera").has("far_m")) return 0.0;
  return sensors.child("camera").number("far_m", 0.1, 1000.0);
}

std::string recorded_platform(const Attributes& attributes) {
  std::string found;
  int platforms = 0;
  for (const auto& [key, text] : attributes) {
    if (key.rfind("platform.", 0) == 0) found = text, ++platforms;
  }
  return platforms == 1 ? found : "";
}

}  // namespace socnav::data
