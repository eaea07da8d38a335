#include "layout.h"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "socnav/core/error.h"

namespace socnav::data::detail {

namespace {

// the largest image side we accept, so that row sizes cannot overflow
constexpr std::int64_t kMaxImageSide = 1 << 15;
// images: at most 16 pairs and 256 KiB of depth per chunk. Small chunks keep cheap what
// each end_episode pays, recompressing the partly filled last chunk (16 rather than 64
// pairs: 30% less time for 10,000 pairs of 80 x 50 in episodes of about 100), and
// deflate's 32 KiB window means bigger chunks barely compress better.
constexpr std::size_t kImageChunkBytes = std::size_t(256) << 10;
constexpr hsize_t kMaxImageChunkRows = 16;
// small columns: few, larger chunks so that `columns()` reads a handful of them
constexpr hsize_t kSmallChunkRows = 1024;

std::size_t dtype_bytes(Dtype dtype) { return dtype == Dtype::Uint8 ? 1 : 4; }

const char* dtype_name(Dtype dtype) {
  switch (dtype) {
    case Dtype::Float32:
      return "float32";
    case Dtype::Uint8:
      return "uint8";
    case Dtype::Int32:
      return "int32";
  }
  return "?";
}

std::string type_text(const H5::DataSet& ds) {
  const std::string bits = std::to_string(8 * ds.getDataType().getSize());
  switch (ds.getTypeClass()) {
    case H5T_FLOAT:
      return "float" + bits;
    case H5T_INTEGER:
      return (ds.getIntType().getSign() == H5T_SGN_NONE ? "uint" : "int") + bits;
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    default:
      return "an unsupported type";
  }
}

bool has_dtype(const H5::DataSet& ds, Dtype dtype) {
  // exact class, size and sign; byte order is converted by HDF5 on read
  const std::size_t size = ds.getDataType().getSize();
  switch (ds.getTypeClass()) {
    case H5T_FLOAT:
      return dtype == Dtype::Float32 && size == 4;
    case H5T_INTEGER: {
      const bool is_signed = ds.getIntType().getSign() != H5T_SGN_NONE;
      return (dtype == Dtype::Int32 && is_signed && size == 4) || (dtype == Dtype::Uint8 && !is_signed && size == 1);
    }
    default:
      return false;
  }
}

std::optional<std::string> read_string_attribute(const H5::H5Object& object, const std::string& name,
                                                 const std::string& path) {
  if (!object.attrExists(name)) return std::nullopt;
  const H5::Attribute attr = object.openAttribute(name);
  if (attr.getTypeClass() != H5T_STRING || attr.getSpace().getSimpleExtentNpoints() != 1) {
    fail(path, "attribute '" + name + "' is not a string");
  }
  std::string value;
  // the attribute's own string type reads both variable- and fixed-length strings
  attr.read(attr.getStrType(), value);
  return value;
}

std::optional<std::int64_t> read_int_attribute(const H5::H5Object& object, const std::string& name,
                                               const std::string& path) {
  if (!object.attrExists(name)) return std::nullopt;
  const H5::Attribute attr = object.openAttribute(name);
  if (attr.getTypeClass() != H5T_INTEGER || attr.getSpace().getSimpleExtentNpoints() != 1) {
    fail(path, "attribute '" + name + "' is not an integer");
  }
  std::int64_t value = 0;
  attr.read(H5::PredType::NATIVE_INT64, &value);
  return value;
}

std::int64_t required_int(const H5::H5File& file, const std::string& name, const std::string& path, std::int64_t lo,
                          std::int64_t hi) {
  const std::optional<std::int64_t> value = read_int_attribute(file, name, path);
  if (!value) fail(path, "no '" + name + "' attribute");
  if (*value < lo || *value > hi) {
    fail(path, "attribute '" + name + "' = " + std::to_string(*value) + " is outside [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  }
  return *value;
}

Attributes read_provenance(const H5::H5File& file, const std::string& path) {
  Attributes attributes;
  if (!file.nameExists(kProvenanceGroup)) return attributes;
  if (file.childObjType(kProvenanceGroup) != H5O_TYPE_GROUP) fail(path, "'provenance' is not a group");
  const H5::Group group = file.openGroup(kProvenanceGroup);
  const int n = group.getNumAttrs();
  for (int i = 0; i < n; ++i) {
    const std::string name = group.openAttribute(unsigned(i)).getName();
    attributes[name] = *read_string_attribute(group, name, path);
  }
  return attributes;
}

herr_t collect_error(unsigned, const H5E_error2_t* error, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(error->desc ? error->desc : "");
  return 0;
}

/// Opens dataset `column` and checks its type and row shape; returns it and its rows.
H5::DataSet open_column(const H5::H5File& file, Column column, DatasetShape shape, const std::string& path,
                        std::int64_t& rows) {
  const ColumnSpec& spec = kColumns[column];
  const std::string name = spec.name;
  if (!file.nameExists(name)) fail(path, "missing dataset '" + name + "'");
  if (file.childObjType(name) != H5O_TYPE_DATASET) fail(path, "'" + name + "' is not a dataset");
  H5::DataSet ds = file.openDataSet(name, dataset_access());
  if (!has_dtype(ds, spec.dtype)) {
    fail(path, "dataset '" + name + "' has type " + type_text(ds) + " but " + dtype_name(spec.dtype) + " was expected");
  }
  const H5::DataSpace space = ds.getSpace();
  const int rank = space.isSimple() ? space.getSimpleExtentNdims() : 0;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  const std::vector<hsize_t> want = row_dims(spec.kind, shape);
  if (dims.size() != want.size() + 1 || !std::equal(want.begin(), want.end(), dims.begin() + 1)) {
    std::string expected = "(N";
    for (hsize_t d : want) expected += ", " + std::to_string(d);
    fail(path, "dataset '" + name + "' has shape " + shape_text(dims) + " but " + expected + ") was expected");
  }
  rows = std::int64_t(dims[0]);
  return ds;
}

}  // namespace

std::vector<hsize_t> row_dims(RowKind kind, DatasetShape shape) {
  const auto h = hsize_t(shape.height), w = hsize_t(shape.width);
  switch (kind) {
    case RowKind::Scalar:
      return {};
    case RowKind::Vector2:
      return {2};
    case RowKind::Image:
      return {h, w};
    case RowKind::ImageRgb:
      return {h, w, 3};
  }
  return {};
}

std::size_t row_bytes(Column column, DatasetShape shape) {
  std::size_t n = dtype_bytes(kColumns[column].dtype);
  for (hsize_t d : row_dims(kColumns[column].kind, shape)) n *= std::size_t(d);
  return n;
}

hsize_t chunk_rows(Column column, DatasetShape shape) {
  const RowKind kind = kColumns[column].kind;
  if (kind != RowKind::Image && kind != RowKind::ImageRgb) return kSmallChunkRows;
  // depth and rgb share one chunk length so a batch touches the same chunks in both
  const std::size_t depth_row = row_bytes(kDepth, shape);
  return std::clamp<hsize_t>(hsize_t(kImageChunkBytes / depth_row), 1, kMaxImageChunkRows);
}

const H5::PredType& memory_type(Dtype dtype) {
  switch (dtype) {
    case Dtype::Float32:
      return H5::PredType::NATIVE_FLOAT;
    case Dtype::Uint8:
      return H5::PredType::NATIVE_UINT8;
    case Dtype::Int32:
      return H5::PredType::NATIVE_INT32;
  }
  return H5::PredType::NATIVE_FLOAT;
}

const H5::PredType& file_type(Dtype dtype) {
  switch (dtype) {
    case Dtype::Float32:
      return H5::PredType::IEEE_F32LE;
    case Dtype::Uint8:
      return H5::PredType::STD_U8LE;
    case Dtype::Int32:
      return H5::PredType::STD_I32LE;
  }
  return H5::PredType::IEEE_F32LE;
}

static_assert(sizeof(std::array<float, 2>) == 2 * sizeof(float), "vector columns are copied as two floats");
static_assert(sizeof(Perspective) == 4 && sizeof(Split) == 4, "enum columns are stored as int32");

void* field(Sample& s, Column column) { return const_cast<void*>(field(static_cast<const Sample&>(s), column)); }

const void* field(const Sample& s, Column column) {
  switch (column) {
    case kDepth:
      return s.depth.data();
    case kRgb:
      return s.rgb.data();
    case kDesiredForce:
      return s.desired_force.data();
    case kSocialForce:
      return s.social_force.data();
    case kAction:
      return s.action.data();
    case kVelocity:
      return s.velocity.data();
    case kPosition:
      return s.position.data();
    case kHeading:
      return &s.heading;
    case kScenario:
      return &s.scenario;
    case kEpisode:
      return &s.episode;
    case kStep:
      return &s.step;
    case kPerspective:
      return &s.perspective;
    case kSplit:
      return &s.split;
    case kColumnCount:
      break;
  }
  assert(false && "no such column");
  return nullptr;
}

void size_images(Sample& sample, DatasetShape shape) {
  const auto pixels = std::size_t(shape.height) * std::size_t(shape.width);
  sample.depth.resize(pixels);
  sample.rgb.resize(3 * pixels);
}

void append_completed(std::vector<std::int32_t>& completed, const std::int32_t* episodes, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    if (completed.empty() || completed.back() != episodes[i]) completed.push_back(episodes[i]);
  }
}

void read_rows(const H5::DataSet& ds, Column column, DatasetShape shape, hsize_t first, hsize_t count, void* out) {
  assert(count > 0);
  std::vector<hsize_t> start{first}, rows{count};
  for (hsize_t d : row_dims(kColumns[column].kind, shape)) {
    start.push_back(0);
    rows.push_back(d);
  }
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, rows.data(), start.data());
  const H5::DataSpace memory_space(int(rows.size()), rows.data());
  ds.read(out, memory_type(kColumns[column].dtype), memory_space, file_space);
}

FileInfo validate(const H5::H5File& file, const std::string& path) {
  FileInfo info;
  // format name and version first: a foreign file should say so, not list missing datasets
  const std::optional<std::string> format = read_string_attribute(file, "format", path);
  if (!format) fail(path, "not a socnav data set (no 'format' attribute)");
  if (*format != kFormatName) {
    fail(path, "not a socnav data set (format is '" + *format + "', expected '" + kFormatName + "')");
  }
  const std::optional<std::int64_t> version = read_int_attribute(file, "format_version", path);
  if (!version) fail(path, "no 'format_version' attribute");
  if (*version != kFormatVersion) {
    fail(path, "format version " + std::to_string(*version) + ", this socnav reads version " +
                   std::to_string(kFormatVersion));
  }
  info.shape.height = int(required_int(file, "height", path, 1, kMaxImageSide));
  info.shape.width = int(required_int(file, "width", path, 1, kMaxImageSide));
  info.committed = read_int_attribute(file, kCommittedAttribute, path);
  if (info.committed && *info.committed < 0) fail(path, "attribute 'committed' is negative");
  for (int c = 0; c < kColumnCount; ++c) {
    info.datasets[c] = open_column(file, Column(c), info.shape, path, info.rows[c]);
  }
  info.attributes = read_provenance(file, path);
  return info;
}

namespace {

/// The descriptions on HDF5's error stack, outermost first; clears the stack.
std::vector<std::string> take_errors() {
  std::vector<std::string> errors;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &errors);
  H5Eclear2(H5E_DEFAULT);
  return errors;
}

}  // namespace

std::string hdf5_detail() {
  const std::vector<std::string> errors = take_errors();
  if (errors.empty()) return "";
  // system errors: just the system's words, not HDF5's whole record of the call
  const std::string& e = errors.back();
  const std::size_t at = e.find("error message = '");
  if (at != std::string::npos) {
    const std::size_t from = at + 17, to = e.find('\'', from);
    return " (" + e.substr(from, to == std::string::npos ? std::string::npos : to - from) + ")";
  }
  return " (" + e + ")";
}

namespace {

/// The sizes in HDF5's "truncated file: eof = N, sblock->base_addr = 0, stored_eof = M".
bool parse_truncation(const std::string& e, unsigned long long& eof, unsigned long long& stored) {
  const std::size_t at = e.find("truncated file"), stored_at = e.find("stored_eof = ");
  return at != std::string::npos && stored_at != std::string::npos &&
         std::sscanf(e.c_str() + at, "truncated file: eof = %llu", &eof) == 1 &&
         std::sscanf(e.c_str() + stored_at, "stored_eof = %llu", &stored) == 1;
}

}  // namespace

std::string open_failure(const std::string& otherwise) {
  const std::vector<std::string> errors = take_errors();
  for (const std::string& e : errors) {
    if (e.find("signature not found") != std::string::npos) return "not an HDF5 file";
    unsigned long long eof = 0, stored = 0;
    if (parse_truncation(e, eof, stored)) {
      return "truncated (" + std::to_string(eof) + " of " + std::to_string(stored) + " bytes)";
    }
    if (e.find("truncated file") != std::string::npos) return "truncated";
    if (e.find("unable to lock") != std::string::npos) {
      return "another process has it open for writing (HDF5 file locking)";
    }
  }
  if (errors.empty()) return otherwise;
  return otherwise.empty() ? errors.back() : otherwise + " (" + errors.back() + ")";
}

H5::H5File open_file(const std::string& path, unsigned flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "cannot open: no such file");
  if (std::filesystem::is_directory(path, ec)) fail(path, "cannot open: it is a folder");
  // outside the try: its destructor is an HDF5 call, which would clear the error stack
  const H5::FileAccPropList fapl = file_access();
  try {
    return H5::H5File(path, flags, H5::FileCreatPropList::DEFAULT, fapl);
  } catch (const H5::Exception&) {
    fail(path, "cannot open: " + open_failure("not an HDF5 file or truncated"));
  }
}

H5::FileAccPropList file_access() {
  H5::FileAccPropList fapl;
  // the HDF5 1.8 file format checksums its metadata, so a damaged file gives an error
  // where the default (1.6) format can crash the library; the 1.10 format is not used
  // because it marks files open for writing, and a killed writer's file could then not
  // be resumed without the h5clear tool
  fapl.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
  return fapl;
}

H5::DSetAccPropList dataset_access() {
  H5::DSetAccPropList dapl;
  // 16 MiB holds a 200-pair batch of 80 x 50 depth or rgb (13 chunks) plus the chunk it
  // shares with the next batch; w0 = 1 evicts fully read or written chunks first
  dapl.setChunkCache(1021, std::size_t(16) << 20, 1.0);
  return dapl;
}

void write_string_attribute(const H5::H5Object& object, const std::string& name, const std::string& value) {
  if (object.attrExists(name)) object.removeAttr(name);
  // fixed-length: stored in the (checksummed) object header, or in dense attribute
  // storage past 64 KiB; variable-length strings would live in HDF5's global heap, which
  // has no checksum, and corrupt heap entries crash or hang the HDF5 library
  H5::StrType type(H5::PredType::C_S1, std::max<std::size_t>(1, value.size()));
  type.setCset(H5T_CSET_UTF8);
  type.setStrpad(H5T_STR_NULLPAD);
  object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value);
}

void write_int_attribute(const H5::H5Object& object, const std::string& name, std::int64_t value,
                         const H5::PredType& type) {
  if (object.attrExists(name)) {
    // in place: `committed` is rewritten at every episode
    H5::Attribute attr = object.openAttribute(name);
    if (attr.getTypeClass() == H5T_INTEGER && attr.getSpace().getSimpleExtentNpoints() == 1) {
      attr.write(H5::PredType::NATIVE_INT64, &value);
      return;
    }
    attr.close();
    object.removeAttr(name);
  }
  object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_INT64, &value);
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) text += (i > 0 ? ", " : "") + std::to_string(dims[i]);
  return text + ")";
}

void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

}  // namespace socnav::data::detail
