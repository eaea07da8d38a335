#pragma once
// The collection's journal (`<data set>.journal`): what `resume` trusts. The HDF5 partial
// file cannot be trusted after a kill: HDF5 rewrites a compressed chunk that holds
// committed pairs when an episode appends to it, and frees and reuses space before its
// metadata reaches the file, so a kill inside an append can leave committed pairs holding
// another episode's bytes (or metadata that crashes the library). The journal is only ever
// appended to, one record per finished episode, each record checksummed and synced before
// the HDF5 file is touched; `resume` keeps the records up to the first torn or damaged one,
// cuts the file there, and writes the HDF5 partial afresh from them.
//
// Layout, little-endian:
//   header:  "SNJRNL01", u32 height, u32 width, u32 attribute count, then per attribute
//            u32 key bytes, key, u32 value bytes, value; u32 CRC-32 of all of it
//   record:  u32 "EPIS", u32 pairs, u64 raw bytes, u64 stored bytes, u32 CRC-32 of the raw
//            bytes, u32 CRC-32 of the 28 bytes before it; then the stored bytes: the raw
//            bytes (every column's rows, column after column) deflated

#include <cstdint>
#include <string>
#include <vector>

#include "socnav/data/dataset.h"

namespace socnav::data::detail {

/// Ends the process after the N-th write or sync the writer makes, when the environment
/// variable SOCNAV_FAULT_AFTER_WRITES is N (a fault-injection hook for the resume tests:
/// a record's bytes go out in two writes, so some N cut one in the middle).
class FaultInjection {
 public:
  FaultInjection();
  /// Counts one write or sync; ends the process (exit status 137, no cleanup) at the N-th.
  void count();

 private:
  std::int64_t after_ = 0, done_ = 0;
};

struct JournalRecord {
  std::int64_t pairs = 0;
  std::uint64_t offset = 0;  ///< of the record's header in the file
};

/// A journal's header and its intact records, read and checked.
struct JournalContents {
  DatasetShape shape;
  Attributes attributes;
  std::vector<JournalRecord> records;
  /// Where the intact records end; bytes beyond it (a torn or damaged record and what
  /// follows) are what `resume` cuts off.
  std::uint64_t intact_bytes = 0;
  std::uint64_t file_bytes = 0;
};

/// Reads the journal at `path`; throws socnav::Error when it is missing or its header is
/// not a socnav journal's. Records are checked (both checksums, the stored bytes inflate to
/// the raw bytes) and the first that fails ends the intact ones.
JournalContents read_journal(const std::string& path);

/// The raw bytes of `record` of a journal of `shape`'s images (checked as in read_journal).
std::vector<unsigned char> read_journal_record(const std::string& path, DatasetShape shape,
                                               const JournalRecord& record);

class JournalWriter {
 public:
  JournalWriter() = default;
  /// A new journal at `path` (replacing any), with its header written and synced.
  static JournalWriter create(const std::string& path, DatasetShape shape, const Attributes& attributes,
                              FaultInjection* faults);
  /// Appends after the intact records of an existing journal, cutting off what follows them.
  static JournalWriter reopen(const std::string& path, const JournalContents& contents, FaultInjection* faults);
  ~JournalWriter();
  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&& other) noexcept;
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// One episode's `pairs` rows, `raw` holding every column's rows column after column:
  /// written and synced (fdatasync) before it returns; throws socnav::Error on a failed
  /// write (a full disk), leaving at most a torn record that a reader drops.
  void append(std::int64_t pairs, const std::vector<unsigned char>& raw);

 private:
  void write_all(const unsigned char* bytes, std::size_t size);
  void sync();
  std::string path_;
  int fd_ = -1;
  FaultInjection* faults_ = nullptr;
};

}  // namespace socnav::data::detail
