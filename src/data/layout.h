#pragma once
// Private to the data module: the on-disk layout (documented at the top of
// dataset_writer.cpp) and the validation shared by the reader and `DatasetWriter::resume`.

#include <H5Cpp.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "socnav/data/dataset.h"

namespace socnav::data::detail {

inline constexpr const char* kFormatName = "socnav-expert-dataset";
inline constexpr const char* kProvenanceGroup = "provenance";
inline constexpr const char* kCommittedAttribute = "committed";

enum class Dtype { Float32, Uint8, Int32 };
/// What one row (one pair) of a column holds.
enum class RowKind { Scalar, Vector2, Image, ImageRgb };

struct ColumnSpec {
  const char* name;
  Dtype dtype;
  RowKind kind;
};

/// Column indices into `kColumns`, in file order.
enum Column : int {
  kDepth,
  kRgb,
  kDesiredForce,
  kSocialForce,
  kAction,
  kVelocity,
  kPosition,
  kHeading,
  kScenario,
  kEpisode,
  kStep,
  kPerspective,
  kSplit,
  kColumnCount
};

inline constexpr std::array<ColumnSpec, kColumnCount> kColumns = {{
    {"depth", Dtype::Float32, RowKind::Image},
    {"rgb", Dtype::Uint8, RowKind::ImageRgb},
    {"desired_force", Dtype::Float32, RowKind::Vector2},
    {"social_force", Dtype::Float32, RowKind::Vector2},
    {"action", Dtype::Float32, RowKind::Vector2},
    {"velocity", Dtype::Float32, RowKind::Vector2},
    {"position", Dtype::Float32, RowKind::Vector2},
    {"heading", Dtype::Float32, RowKind::Scalar},
    {"scenario", Dtype::Int32, RowKind::Scalar},
    {"episode", Dtype::Int32, RowKind::Scalar},
    {"step", Dtype::Int32, RowKind::Scalar},
    {"perspective", Dtype::Int32, RowKind::Scalar},
    {"split", Dtype::Int32, RowKind::Scalar},
}};

/// The dims of one row: {} for a scalar, {2}, {H, W} or {H, W, 3}.
std::vector<hsize_t> row_dims(RowKind kind, DatasetShape shape);
/// Bytes of one row in memory.
std::size_t row_bytes(Column column, DatasetShape shape);
/// Pairs per chunk along the sample axis (images: about 1 MiB of depth per chunk).
hsize_t chunk_rows(Column column, DatasetShape shape);

const H5::PredType& memory_type(Dtype dtype);
/// Little-endian on every host, so files are the same everywhere.
const H5::PredType& file_type(Dtype dtype);

/// Where column `column` of `sample` lives; images must already have their size.
void* field(Sample& sample, Column column);
const void* field(const Sample& sample, Column column);
/// Gives the sample's images the size `shape` needs (no allocation when they have it).
void size_images(Sample& sample, DatasetShape shape);

/// Appends to `completed` the episode id of every run of equal ids in `episodes` that
/// continues no run already there (the rule both `end_episode` and `resume` use).
void append_completed(std::vector<std::int32_t>& completed, const std::int32_t* episodes, std::size_t count);

/// Rows [first, first + count) of `column` into `out`, in one hyperslab read (count > 0).
void read_rows(const H5::DataSet& ds, Column column, DatasetShape shape, hsize_t first, hsize_t count, void* out);

/// What validation found in a file of our format.
struct FileInfo {
  DatasetShape shape;
  Attributes attributes;
  std::optional<std::int64_t> committed;
  std::array<H5::DataSet, kColumnCount> datasets;
  /// Rows (pairs) of each dataset; equal in a finished file.
  std::array<std::int64_t, kColumnCount> rows{};
};

/// Checks the format attributes and every dataset's type and row shape; throws
/// socnav::Error naming `path` and the first problem. HDF5 exceptions pass through.
FileInfo validate(const H5::H5File& file, const std::string& path);

/// Opens `path` (flags: H5F_ACC_RDONLY or H5F_ACC_RDWR); throws socnav::Error when it
/// does not exist or is not a readable HDF5 file.
H5::H5File open_file(const std::string& path, unsigned flags);

// HDF5 keeps the reason for a failure on its error stack until the next HDF5 call
// (a destructor closing a handle is one), so these are called first in a catch block.

/// Why H5Fopen or H5Fcreate just failed, in words: "not an HDF5 file", "truncated (N of M
/// bytes)", "another process has it open for writing (HDF5 file locking)", or else
/// `otherwise` followed by HDF5's innermost message in parentheses (just that message when
/// `otherwise` is empty). Clears the error stack.
std::string open_failure(const std::string& otherwise);
/// " (HDF5's innermost message)" for the call that just failed, or "" when HDF5 has
/// nothing; clears the error stack.
std::string hdf5_detail();

/// The file access list for every file we create or open: the HDF5 1.8 format.
H5::FileAccPropList file_access();

/// A dataset access list with a chunk cache big enough for a training batch.
H5::DSetAccPropList dataset_access();

/// Replaces (or creates) a scalar attribute.
void write_string_attribute(const H5::H5Object& object, const std::string& name, const std::string& value);
void write_int_attribute(const H5::H5Object& object, const std::string& name, std::int64_t value,
                         const H5::PredType& type);

/// "(10, 50, 80)".
std::string shape_text(const std::vector<hsize_t>& dims);

[[noreturn]] void fail(const std::string& path, const std::string& what);

}  // namespace socnav::data::detail
