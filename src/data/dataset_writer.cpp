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
// Writing goes to `<path>.partial`, and every finished episode first to the journal
// `<path>.journal` (journal.h): pairs are kept in memory until `end_episode` (one
// episode's worth), which appends them to the journal as one checksummed record and syncs
// it, then appends them to the partial file, flushes, raises `committed` and flushes again.
// Between episodes no file is touched, so a crash or kill of the process loses at most the
// current episode. `resume` trusts the journal alone: it keeps its intact records, cuts off
// a torn one, and writes the partial file afresh from them (a kill inside an HDF5 append can
// leave committed pairs damaged there). `completed_episodes()` lists the `episode` column's
// runs of equal ids, so the collector can replay its plan. `finish` commits pairs appended
// since the last `end_episode` as a last episode, renames the partial file to `path` and
// removes the journal. No object header keeps a timestamp, so the same appends give the
// same file, byte for byte (a resumed file too).

#include <cassert>
#include <cstring>
#include <filesystem>
#include <set>

#include "journal.h"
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

void check_resumable(const std::string& path, const JournalContents& journal, DatasetShape shape,
                     const Attributes& given, const AttributeCheck& equivalent) {
  if (journal.shape.height != shape.height || journal.shape.width != shape.width) {
    fail(path, "cannot resume: the partial file has " + std::to_string(journal.shape.height) + " x " +
                   std::to_string(journal.shape.width) + " images (height x width) but " + std::to_string(shape.height) +
                   " x " + std::to_string(shape.width) + " were asked for");
  }
  check_same_attributes(path, journal.attributes, given, equivalent);
}

}  // namespace

struct DatasetWriter::Impl {
  std::string path;
  std::string partial;
  std::string journal_path;
  DatasetShape shape;
  FaultInjection faults;
  JournalWriter journal;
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

  void create_partial(const Attributes& attributes);
  void write_pending();
  void commit_pending_to_partial(std::int64_t new_committed);
  std::vector<unsigned char> pending_bytes() const;
  void take_pending_bytes(const std::vector<unsigned char>& raw, std::int64_t pairs);
  void close();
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

/// One episode's pending pairs as the journal keeps them: every column's rows, column after column.
std::vector<unsigned char> DatasetWriter::Impl::pending_bytes() const {
  std::vector<unsigned char> raw;
  for (const auto& column : pending) raw.insert(raw.end(), column.begin(), column.end());
  return raw;
}

/// The pending pairs from a journal record's bytes.
void DatasetWriter::Impl::take_pending_bytes(const std::vector<unsigned char>& raw, std::int64_t pairs) {
  std::size_t at = 0;
  for (int c = 0; c < kColumnCount; ++c) {
    const std::size_t n = std::size_t(pairs) * row_bytes(Column(c), shape);
    pending[c].assign(raw.begin() + std::ptrdiff_t(at), raw.begin() + std::ptrdiff_t(at + n));
    at += n;
  }
  pending_episodes.resize(std::size_t(pairs));
  std::memcpy(pending_episodes.data(), pending[kEpisode].data(), pending[kEpisode].size());
}

/// The pending pairs into the partial file, flushed before the count that vouches for them.
void DatasetWriter::Impl::commit_pending_to_partial(std::int64_t new_committed) {
  write_pending();
  faults.count();
  file.flush(H5F_SCOPE_GLOBAL);
  faults.count();
  write_int_attribute(file, kCommittedAttribute, new_committed, H5::PredType::STD_I64LE);
  faults.count();
  file.flush(H5F_SCOPE_GLOBAL);
  faults.count();
}

/// A new partial file (replacing any) with the format's attributes, `attributes` as
/// provenance and empty columns.
void DatasetWriter::Impl::create_partial(const Attributes& attributes) {
  const H5::FileAccPropList fapl = file_access();  // outside the try: see open_failure
  try {
    // no timestamps in the root group's header either (see create_column)
    H5::FileCreatPropList fcpl;
    H5Pset_obj_track_times(fcpl.getId(), false);
    file = H5::H5File(partial, H5F_ACC_TRUNC, fcpl, fapl);
  } catch (const H5::Exception&) {
    // not ours to remove: it may be another writer's live partial file
    fail(partial, "cannot create: " + open_failure(""));
  }
  open = true;
  try {
    write_string_attribute(file, "format", kFormatName);
    write_int_attribute(file, "format_version", kFormatVersion, H5::PredType::STD_I32LE);
    write_int_attribute(file, "height", shape.height, H5::PredType::STD_I32LE);
    write_int_attribute(file, "width", shape.width, H5::PredType::STD_I32LE);
    write_int_attribute(file, kCommittedAttribute, 0, H5::PredType::STD_I64LE);
    const H5::Group provenance = create_untimed_group(file, kProvenanceGroup);
    for (const auto& [key, value] : attributes) write_string_attribute(provenance, key, value);
    for (int c = 0; c < kColumnCount; ++c) datasets[c] = create_column(file, Column(c), shape);
    file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    close_quietly();
    std::error_code ec;
    fs::remove(partial, ec);
    fail(partial, "cannot create the data set file" + hdf5_detail());
  }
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
  impl->journal_path = path + ".journal";
  impl->journal = JournalWriter::create(impl->journal_path, shape, attributes, &impl->faults);
  impl->create_partial(attributes);
  impl_ = std::move(impl);
}

DatasetWriter DatasetWriter::resume(const std::string& path, DatasetShape shape, const Attributes& attributes,
                                    const AttributeCheck& equivalent) {
  check_shape(path, shape);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->partial = path + ".partial";
  impl->shape = shape;
  impl->journal_path = path + ".journal";
  const std::string& partial = impl->partial;
  std::error_code ec;
  if (!fs::exists(partial, ec)) fail(partial, "cannot resume: no such file (nothing to resume)");
  H5::Exception::dontPrint();
  const JournalContents journal = read_journal(impl->journal_path);
  check_resumable(partial, journal, shape, attributes, equivalent);
  impl->journal = JournalWriter::reopen(impl->journal_path, journal, &impl->faults);
  impl->create_partial(journal.attributes);
  try {
    for (const JournalRecord& record : journal.records) {
      impl->take_pending_bytes(read_journal_record(impl->journal_path, shape, record), record.pairs);
      impl->commit_pending_to_partial(impl->committed + record.pairs);
      impl->committed += record.pairs;
      append_completed(impl->completed, impl->pending_episodes.data(), impl->pending_episodes.size());
    }
  } catch (const H5::Exception&) {
    impl->write_failed = true;
    fail(partial, "cannot resume: cannot write the partial file afresh" + hdf5_detail());
  }
  for (auto& column : impl->pending) column.clear();
  impl->pending_episodes.clear();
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
  // the journal first: what resume trusts is synced before the partial file is touched
  m.journal.append(std::int64_t(m.pending_episodes.size()), m.pending_bytes());
  try {
    m.commit_pending_to_partial(committed);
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
  m.journal = JournalWriter();
  fs::remove(m.journal_path, ec);
}

}  // namespace socnav::data
