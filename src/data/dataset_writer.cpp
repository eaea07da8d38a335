// The expert data set on disk (format "socnav-expert-dataset", version 1): one HDF5 file.
//
// Datasets at the root, N pairs along the first axis (little-endian on every host):
//
//   name           shape          dtype    contents
//   depth          (N, H, W)      float32  z-depth, metres, row 0 at the top
//   rgb            (N, H, W, 3)   uint8    RGB, interleaved
//   desired_force  (N, 2)         float32  unit vector to the agent's target
//   social_force   (N, 2)         float32  social force from the visible pedestrians
//   action         (N, 2)         float32  expert command / platform top speed
//   velocity       (N, 2)         float32  agent velocity, m/s
//   position       (N, 2)         float32  world-frame position, m
//   heading        (N)            float32  world-frame heading, rad
//   scenario       (N)            int32    scenario index
//   episode        (N)            int32    episode id
//   step           (N)            int32    step within the episode
//   perspective    (N)            int32    0 robot, 1 pedestrian
//   split          (N)            int32    0 train, 1 eval
//
// Every dataset is chunked along the sample axis with unlimited maximum N: depth and rgb
// in chunks of 16 pairs (fewer for images over 16,384 pixels, so that a depth chunk stays
// within 256 KiB), the small columns in chunks of 1024 pairs. Compression: shuffle (not
// for uint8, where it does nothing) then deflate level 3, the best of zlib's fast levels:
// 10,000 pairs of 80 x 50 write in about 1 s on one core (3.5 s if every depth pixel is
// noisy), where level 6 takes 1.5 to 2 times as long.
//
// Root attributes: `format` = "socnav-expert-dataset" (string), `format_version` = 1,
// `height`, `width` (int32), `committed` (int64: pairs of completed episodes; equals N in
// a finished file, which readers check). Provenance (`Attributes`, and `finish`'s final attributes,
// which replace equal keys) are attributes of the group `/provenance`, one per key, each
// a fixed-length UTF-8 string as long as its value (any length fits: a whole YAML
// config; h5py returns them as bytes). File format: HDF5 1.8 (libver bounds v18),
// readable by HDF5 1.8 and later; its object headers are checksummed, so damaged
// metadata gives an error instead of crashing the HDF5 library (damage to a chunk index
// or to an attribute value over 64 KiB can still go unnoticed).
//
// Writing goes to `<path>.partial`. Pairs are kept in memory until `end_episode` (one
// episode's worth), which appends them, flushes, then raises `committed` and flushes
// again: between episodes the file is never touched, so a crash or kill of the process
// loses at most the current episode (not a power cut: there is no fsync), and rows beyond
// `committed` (a crash inside `end_episode`) are dropped by `resume`.
// `completed_episodes()` lists the `episode` column's runs of equal ids, so `resume` can
// rebuild it. `finish` commits pairs appended since the last `end_episode` as a last
// episode and renames the partial file to `path`. No object header keeps a timestamp, so the
// same appends give the same file, byte for byte (a resumed file, the same content).

#include <cassert>
#include <cstring>
#include <filesystem>
#include <set>

#include "layout.h"
#include "socnav/core/error.h"
#include "socnav/data/dataset.h"

namespace socnav::data {

using namespace detail;
namespace fs = std::filesystem;

namespace {

constexpr int kDeflateLevel = 3;

void check_shape(const std::string& path, DatasetShape shape) {
  if (shape.height <= 0 || shape.width <= 0) {
    fail(path, "data set image shape " + std::to_string(shape.height) + " x " + std::to_string(shape.width) +
                   " (height x width) must be positive");
  }
}

void check_attribute_names(const std::string& path, const Attributes& attributes) {
  for (const auto& [key, value] : attributes) {
    if (key.empty() || key == ".") fail(path, "attribute names must not be empty or '.'");
  }
}

H5::DataSet create_column(const H5::H5File& file, Column column, DatasetShape shape) {
  const ColumnSpec& spec = kColumns[column];
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows(column, shape)};
  for (hsize_t d : row_dims(spec.kind, shape)) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  const int rank = int(dims.size());
  H5::DSetCreatPropList dcpl;
  dcpl.setChunk(rank, chunk.data());
  if (spec.dtype != Dtype::Uint8) dcpl.setShuffle();
  dcpl.setDeflate(kDeflateLevel);
  // no timestamps in object headers: the same data gives the same file
  H5Pset_obj_track_times(dcpl.getId(), false);
  return file.createDataSet(spec.name, file_type(spec.dtype), H5::DataSpace(rank, dims.data(), max_dims.data()), dcpl,
                            dataset_access());
}

/// A group without timestamps in its header (the C++ API of HDF5 1.10 takes no group
/// creation properties): made with the C API, then opened as usual.
H5::Group create_untimed_group(const H5::H5File& file, const char* name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(file.getId(), name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("create_untimed_group", std::string("cannot create ") + name);
  H5Gclose(id);
  return file.openGroup(name);
}

/// 'value', shortened and on one line, for error messages.
std::string quoted(const std::string& value) {
  std::string s;
  for (char ch : value.substr(0, 40)) s += ch == '\n' ? std::string("\\n") : std::string(1, ch);
  return "'" + s + (value.size() > 40 ? "...'" : "'");
}

/// Throws naming the first key (in sorted order) whose value differs.
void check_same_attributes(const std::string& path, const Attributes& stored, const Attributes& given,
                           const AttributeCheck& equivalent) {
  std::set<std::string> keys;
  for (const auto& kv : stored) keys.insert(kv.first);
  for (const auto& kv : given) keys.insert(kv.first);
  for (const std::string& key : keys) {
    const auto s = stored.find(key);
    const auto g = given.find(key);
    if (s == stored.end()) fail(path, "cannot resume: attribute '" + key + "' was given but the partial file has none");
    if (g == given.end()) fail(path, "cannot resume: attribute '" + key + "' is in the partial file but not given");
    if (equivalent) {
      const std::string difference = equivalent(key, s->second, g->second);
      if (!difference.empty()) fail(path, "cannot resume: " + difference);
    } else if (s->second != g->second) {
      fail(path, "cannot resume: attribute '" + key + "' is " + quoted(s->second) + " in the partial file but " +
                     quoted(g->second) + " was given");
    }
  }
}

void check_resumable(const std::string& path, const FileInfo& info, DatasetShape shape, const Attributes& given,
                     const AttributeCheck& equivalent) {
  if (info.shape.height != shape.height || info.shape.width != shape.width) {
    fail(path, "cannot resume: the partial file has " + std::to_string(info.shape.height) + " x " +
                   std::to_string(info.shape.width) + " images (height x width) but " + std::to_string(shape.height) +
                   " x " + std::to_string(shape.width) + " were asked for");
  }
  check_same_attributes(path, info.attributes, given, equivalent);
  if (!info.committed) fail(path, "cannot resume: no 'committed' attribute");
  for (int c = 0; c < kColumnCount; ++c) {
    if (info.rows[c] < *info.committed) {
      fail(path, "cannot resume: dataset '" + std::string(kColumns[c].name) + "' has " + std::to_string(info.rows[c]) +
                     " pairs but " + std::to_string(*info.committed) + " are committed");
    }
  }
}

}  // namespace

struct DatasetWriter::Impl {
  std::string path;
  std::string partial;
  DatasetShape shape;
  // declared before the datasets, so they are closed first
  H5::H5File file;
  std::array<H5::DataSet, kColumnCount> datasets;
  // pairs appended since the last end_episode, column by column, as they go to disk
  std::array<std::vector<unsigned char>, kColumnCount> pending;
  std::vector<std::int32_t> pending_episodes;
  std::int64_t committed = 0;
  std::vector<std::int32_t> completed;
  bool open = false;
  /// A write failed (a full disk, a file size limit): HDF5 then crashes when it closes the
  /// file, at once or at exit, so such a writer is left as it is (its .partial stays).
  bool write_failed = false;

  ~Impl() { close_quietly(); }

  void require_open(const char* what) const {
    if (!open) fail(path, std::string(what) + ": the data set is already finished");
  }

  void write_pending();
  void close();
  static void rebuild_truncated(const std::string& partial, std::uint64_t recorded_bytes);
  void close_quietly() noexcept {
    try {
      close();
    } catch (...) {
      // a destructor must not throw; the partial file stays for resume
    }
  }
};

void DatasetWriter::Impl::write_pending() {
  const auto first = hsize_t(committed), n = hsize_t(pending_episodes.size());
  for (int c = 0; c < kColumnCount; ++c) {
    std::vector<hsize_t> dims{first + n}, start{first}, count{n};
    for (hsize_t d : row_dims(kColumns[c].kind, shape)) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
    }
    H5::DataSet& ds = datasets[c];
    ds.extend(dims.data());
    H5::DataSpace file_space = ds.getSpace();
    file_space.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    const H5::DataSpace memory_space(int(count.size()), count.data());
    ds.write(pending[c].data(), memory_type(kColumns[c].dtype), memory_space, file_space);
  }
}

// A write that failed half-way (a full disk, a file size limit) can leave the partial file
// shorter than HDF5's own records of it, and HDF5 refuses to open such a file. Its committed
// episodes were flushed before the failure, so they are read from a copy padded to the
// recorded size and written afresh, episode by episode as the writer wrote them, into a file
// that then replaces it. An episode that no longer reads back (its chunk was being moved by
// the failed write) is dropped with every one after it: collect runs them again. The partial
// file stays as it was until its replacement is complete.
void DatasetWriter::Impl::rebuild_truncated(const std::string& partial, std::uint64_t recorded_bytes) {
  const std::string padded = partial + ".padded", rebuilt = partial + ".rebuilt";
  const auto remove_copies = [&] {
    std::error_code ignored;
    fs::remove(padded, ignored);
    fs::remove(rebuilt + ".partial", ignored);
  };
  std::error_code ec;
  fs::copy_file(partial, padded, fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::resize_file(padded, recorded_bytes, ec);
  if (ec) {
    remove_copies();
    fail(partial, "cannot resume: a failed write left it short, and the copy to rebuild it from cannot be made (" +
                      ec.message() + ")");
  }
  try {
    const H5::H5File source = open_file(padded, H5F_ACC_RDONLY);
    const FileInfo info = validate(source, partial);
    const std::int64_t committed = info.committed.value_or(0);
    for (std::int64_t rows : info.rows) {
      if (rows < committed) fail(partial, "cannot resume: fewer pairs than 'committed' says");
    }
    std::vector<std::int32_t> episodes(std::size_t(committed), 0);
    if (committed > 0) read_rows(info.datasets[kEpisode], kEpisode, info.shape, 0, episodes.size(), episodes.data());
    DatasetWriter out(rebuilt, info.shape, info.attributes);
    Impl& m = *out.impl_;
    for (std::size_t first = 0, end = first; first < episodes.size(); first = end) {
      while (end < episodes.size() && episodes[end] == episodes[first]) ++end;
      try {
        for (int c = 0; c < kColumnCount; ++c) {
          m.pending[c].resize((end - first) * row_bytes(Column(c), info.shape));
          read_rows(info.datasets[c], Column(c), info.shape, first, end - first, m.pending[c].data());
        }
      } catch (const H5::Exception&) {
        H5Eclear2(H5E_DEFAULT);
        break;
      }
      m.pending_episodes.assign(episodes.begin() + std::ptrdiff_t(first), episodes.begin() + std::ptrdiff_t(end));
      out.end_episode();
    }
    m.close();
  } catch (const H5::Exception&) {
    const std::string detail = hdf5_detail();
    remove_copies();
    fail(partial, "cannot resume: a failed write left it short and damaged" + detail);
  } catch (const Error&) {
    remove_copies();
    throw;
  }
  fs::rename(rebuilt + ".partial", partial, ec);
  remove_copies();
  if (ec) fail(partial, "cannot resume: cannot replace it with its rebuilt copy (" + ec.message() + ")");
}

void DatasetWriter::Impl::close() {
  if (!open) return;
  open = false;
  // every object, also after one fails (a full disk): each one left open prints at exit
  bool failed = false;
  for (H5::DataSet& ds : datasets) {
    try {
      ds.close();
    } catch (const H5::Exception&) {
      failed = true;
    }
  }
  try {
    file.close();
  } catch (const H5::Exception&) {
    failed = true;
  }
  if (failed) throw H5::FileIException("DatasetWriter::close", "cannot close the file");
}

DatasetWriter::DatasetWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

DatasetWriter::DatasetWriter(const std::string& path, DatasetShape shape, const Attributes& attributes) {
  check_shape(path, shape);
  check_attribute_names(path, attributes);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->partial = path + ".partial";
  impl->shape = shape;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) fail(path, "cannot create folder " + parent.string() + ": " + ec.message());
  H5::Exception::dontPrint();
  const H5::FileAccPropList fapl = file_access();  // outside the try: see open_failure
  try {
    // no timestamps in the root group's header either (see create_column)
    H5::FileCreatPropList fcpl;
    H5Pset_obj_track_times(fcpl.getId(), false);
    impl->file = H5::H5File(impl->partial, H5F_ACC_TRUNC, fcpl, fapl);
  } catch (const H5::Exception&) {
    // not ours to remove: it may be another writer's live partial file
    fail(impl->partial, "cannot create: " + open_failure(""));
  }
  impl->open = true;
  try {
    write_string_attribute(impl->file, "format", kFormatName);
    write_int_attribute(impl->file, "format_version", kFormatVersion, H5::PredType::STD_I32LE);
    write_int_attribute(impl->file, "height", shape.height, H5::PredType::STD_I32LE);
    write_int_attribute(impl->file, "width", shape.width, H5::PredType::STD_I32LE);
    write_int_attribute(impl->file, kCommittedAttribute, 0, H5::PredType::STD_I64LE);
    const H5::Group provenance = create_untimed_group(impl->file, kProvenanceGroup);
    for (const auto& [key, value] : attributes) write_string_attribute(provenance, key, value);
    for (int c = 0; c < kColumnCount; ++c) impl->datasets[c] = create_column(impl->file, Column(c), shape);
    impl->file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    impl->close_quietly();
    fs::remove(impl->partial, ec);
    fail(impl->partial, "cannot create the data set file" + hdf5_detail());
  }
  impl_ = std::move(impl);
}

DatasetWriter DatasetWriter::resume(const std::string& path, DatasetShape shape, const Attributes& attributes,
                                    const AttributeCheck& equivalent) {
  check_shape(path, shape);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->partial = path + ".partial";
  impl->shape = shape;
  const std::string& partial = impl->partial;
  std::error_code ec;
  if (!fs::exists(partial, ec)) fail(partial, "cannot resume: no such file (nothing to resume)");
  H5::Exception::dontPrint();
  if (const auto recorded_bytes = recorded_size_of_truncated(partial))
    Impl::rebuild_truncated(partial, *recorded_bytes);
  impl->file = open_file(partial, H5F_ACC_RDWR);
  impl->open = true;
  try {
    FileInfo info = validate(impl->file, partial);
    impl->datasets = info.datasets;
    check_resumable(partial, info, shape, attributes, equivalent);
    impl->committed = *info.committed;
    // drop rows a crash inside end_episode wrote beyond the committed count
    for (int c = 0; c < kColumnCount; ++c) {
      if (info.rows[c] == impl->committed) continue;
      std::vector<hsize_t> dims{hsize_t(impl->committed)};
      for (hsize_t d : row_dims(kColumns[c].kind, shape)) dims.push_back(d);
      if (H5Dset_extent(impl->datasets[c].getId(), dims.data()) < 0) {
        fail(partial, "cannot resume: cannot truncate dataset '" + std::string(kColumns[c].name) + "'");
      }
    }
    std::vector<std::int32_t> episodes(std::size_t(impl->committed));
    if (!episodes.empty()) read_rows(impl->datasets[kEpisode], kEpisode, shape, 0, episodes.size(), episodes.data());
    append_completed(impl->completed, episodes.data(), episodes.size());
    impl->file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    fail(partial, "cannot resume: the file is damaged" + hdf5_detail());
  }
  return DatasetWriter(std::move(impl));
}

DatasetWriter::~DatasetWriter() {
  // deliberately not destroyed (above): a few objects until the process, which reports
  // the failure and exits, ends
  if (impl_ && impl_->write_failed) (void)impl_.release();
}
DatasetWriter::DatasetWriter(DatasetWriter&&) noexcept = default;
DatasetWriter& DatasetWriter::operator=(DatasetWriter&& other) noexcept {
  if (impl_ && impl_->write_failed) (void)impl_.release();
  impl_ = std::move(other.impl_);
  return *this;
}

void DatasetWriter::append(const Sample& sample) {
  assert(impl_ && "use of a moved-from DatasetWriter");
  Impl& m = *impl_;
  m.require_open("append");
  const std::size_t pixels = std::size_t(m.shape.height) * std::size_t(m.shape.width);
  if (sample.depth.size() != pixels || sample.rgb.size() != 3 * pixels) {
    fail(m.partial, "a pair has " + std::to_string(sample.depth.size()) + " depth values and " +
                        std::to_string(sample.rgb.size()) + " rgb bytes but " + std::to_string(m.shape.height) + " x " +
                        std::to_string(m.shape.width) + " images need " + std::to_string(pixels) + " and " +
                        std::to_string(3 * pixels));
  }
  for (int c = 0; c < kColumnCount; ++c) {
    const auto* bytes = static_cast<const unsigned char*>(field(sample, Column(c)));
    m.pending[c].insert(m.pending[c].end(), bytes, bytes + row_bytes(Column(c), m.shape));
  }
  m.pending_episodes.push_back(sample.episode);
}

void DatasetWriter::end_episode() {
  assert(impl_ && "use of a moved-from DatasetWriter");
  Impl& m = *impl_;
  m.require_open("end_episode");
  if (m.pending_episodes.empty()) return;
  const auto committed = m.committed + std::int64_t(m.pending_episodes.size());
  try {
    m.write_pending();
    // the pairs reach the file before the count that vouches for them
    m.file.flush(H5F_SCOPE_GLOBAL);
    write_int_attribute(m.file, kCommittedAttribute, committed, H5::PredType::STD_I64LE);
    m.file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    // state unchanged: a retry rewrites the same rows
    m.write_failed = true;
    fail(m.partial, "cannot write pairs" + hdf5_detail());
  }
  m.committed = committed;
  append_completed(m.completed, m.pending_episodes.data(), m.pending_episodes.size());
  for (auto& column : m.pending) column.clear();  // keeps the capacity for the next episode
  m.pending_episodes.clear();
}

std::int64_t DatasetWriter::committed() const {
  assert(impl_ && "use of a moved-from DatasetWriter");
  return impl_->committed;
}

const std::vector<std::int32_t>& DatasetWriter::completed_episodes() const {
  assert(impl_ && "use of a moved-from DatasetWriter");
  return impl_->completed;
}

void DatasetWriter::finish(const Attributes& final_attributes) {
  assert(impl_ && "use of a moved-from DatasetWriter");
  Impl& m = *impl_;
  m.require_open("finish");
  check_attribute_names(m.partial, final_attributes);
  // pairs appended after the last end_episode belong to a last episode: keep them
  end_episode();
  try {
    H5::Group provenance = m.file.openGroup(kProvenanceGroup);
    for (const auto& [key, value] : final_attributes) write_string_attribute(provenance, key, value);
    // what DatasetReader::complete reports: the writer finished, nothing is missing
    write_string_attribute(provenance, "complete", "true");
    provenance.close();
    m.close();
  } catch (const H5::Exception&) {
    m.write_failed = true;
    fail(m.partial, "cannot finish the data set" + hdf5_detail());
  }
  std::error_code ec;
  fs::rename(m.partial, m.path, ec);
  if (ec) fail(m.path, "cannot rename " + m.partial + " to it: " + ec.message());
}

}  // namespace socnav::data
