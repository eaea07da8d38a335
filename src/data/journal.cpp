#include "journal.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>

#include "layout.h"
#include "socnav/core/error.h"

namespace socnav::data::detail {
namespace {

constexpr char kMagic[8] = {'S', 'N', 'J', 'R', 'N', 'L', '0', '1'};
constexpr std::uint32_t kRecordMagic = 0x53495045;  // "EPIS" read as little-endian bytes
constexpr std::size_t kRecordHeaderBytes = 32;
// records beyond these sizes are damage, not data: an episode of 10^6 pairs of 4096 x
// 4096 images does not fit in memory anyway
constexpr std::uint64_t kMaxRecordBytes = std::uint64_t(1) << 40;
constexpr std::uint32_t kMaxAttributes = 100000, kMaxTextBytes = 1u << 30;

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
void put_u64(std::vector<unsigned char>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
std::uint32_t get_u32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint32_t crc(const unsigned char* bytes, std::size_t size) {
  uLong c = crc32(0L, Z_NULL, 0);
  // zlib takes at most 4 GiB a call
  for (std::size_t done = 0; done < size;) {
    const auto n = uInt(std::min<std::size_t>(size - done, std::numeric_limits<uInt>::max()));
    c = crc32(c, bytes + done, n);
    done += n;
  }
  return std::uint32_t(c);
}

std::vector<unsigned char> header_bytes(DatasetShape shape, const Attributes& attributes) {
  std::vector<unsigned char> h(kMagic, kMagic + sizeof kMagic);
  put_u32(h, std::uint32_t(shape.height));
  put_u32(h, std::uint32_t(shape.width));
  put_u32(h, std::uint32_t(attributes.size()));
  for (const auto& [key, value] : attributes) {
    for (const std::string* text : {&key, &value}) {
      put_u32(h, std::uint32_t(text->size()));
      h.insert(h.end(), text->begin(), text->end());
    }
  }
  put_u32(h, crc(h.data(), h.size()));
  return h;
}

/// Reads the journal's header from `in`; throws naming `path` when it is no journal's.
void read_header(std::ifstream& in, const std::string& path, JournalContents& out) {
  std::vector<unsigned char> h(sizeof kMagic + 12);
  const auto not_a_journal = [&](const std::string& why) {
    fail(path, "cannot resume: not a socnav collection journal (" + why +
                   "); delete it and the .partial file to start over");
  };
  if (!in.read(reinterpret_cast<char*>(h.data()), std::streamsize(h.size()))) not_a_journal("too short");
  if (std::memcmp(h.data(), kMagic, sizeof kMagic) != 0) not_a_journal("another file's first bytes");
  out.shape.height = int(get_u32(h.data() + 8));
  out.shape.width = int(get_u32(h.data() + 12));
  const std::uint32_t count = get_u32(h.data() + 16);
  if (count > kMaxAttributes) not_a_journal("a damaged header");
  for (std::uint32_t a = 0; a < count; ++a) {
    std::string texts[2];
    for (std::string& text : texts) {
      unsigned char n[4];
      if (!in.read(reinterpret_cast<char*>(n), 4)) not_a_journal("a torn header");
      const std::uint32_t size = get_u32(n);
      if (size > kMaxTextBytes) not_a_journal("a damaged header");
      text.resize(size);
      if (!in.read(text.data(), std::streamsize(size))) not_a_journal("a torn header");
      put_u32(h, size);
      h.insert(h.end(), text.begin(), text.end());
    }
    out.attributes[texts[0]] = texts[1];
  }
  unsigned char stored[4];
  if (!in.read(reinterpret_cast<char*>(stored), 4) || get_u32(stored) != crc(h.data(), h.size())) {
    not_a_journal("a damaged header");
  }
  out.intact_bytes = std::uint64_t(in.tellg());
}

struct RecordHeader {
  std::uint32_t pairs = 0, raw_crc = 0;
  std::uint64_t raw_bytes = 0, stored_bytes = 0;
};

std::uint64_t bytes_per_pair(DatasetShape shape) {
  std::uint64_t n = 0;
  for (int c = 0; c < kColumnCount; ++c) n += row_bytes(Column(c), shape);
  return n;
}

/// The record header at the stream's position, or nothing when it is torn or damaged.
std::optional<RecordHeader> read_record_header(std::ifstream& in, std::uint64_t pair_bytes) {
  unsigned char h[kRecordHeaderBytes];
  if (!in.read(reinterpret_cast<char*>(h), kRecordHeaderBytes)) return std::nullopt;
  if (get_u32(h) != kRecordMagic || get_u32(h + 28) != crc(h, 28)) return std::nullopt;
  RecordHeader r{get_u32(h + 4), get_u32(h + 24), get_u64(h + 8), get_u64(h + 16)};
  if (r.pairs == 0 || r.raw_bytes != r.pairs * pair_bytes || r.raw_bytes > kMaxRecordBytes ||
      r.stored_bytes > kMaxRecordBytes) {
    return std::nullopt;
  }
  return r;
}

/// The record's raw bytes, or nothing when its stored bytes are torn or fail a check.
std::optional<std::vector<unsigned char>> read_record_body(std::ifstream& in, const RecordHeader& r,
                                                           std::uint64_t file_bytes) {
  if (std::uint64_t(in.tellg()) + r.stored_bytes > file_bytes) return std::nullopt;
  std::vector<unsigned char> stored(r.stored_bytes), raw(r.raw_bytes);
  if (!in.read(reinterpret_cast<char*>(stored.data()), std::streamsize(stored.size()))) return std::nullopt;
  uLongf raw_size = uLongf(raw.size());
  if (uncompress(raw.data(), &raw_size, stored.data(), uLong(stored.size())) != Z_OK || raw_size != raw.size()) {
    return std::nullopt;
  }
  if (crc(raw.data(), raw.size()) != r.raw_crc) return std::nullopt;
  return raw;
}

std::ifstream open_journal(const std::string& path, std::uint64_t& file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot resume: no journal (" + std::string(std::strerror(errno)) +
                          "); a .partial without one was written by an older socnav: delete it to start over");
  in.seekg(0, std::ios::end);
  file_bytes = std::uint64_t(in.tellg());
  in.seekg(0);
  return in;
}

}  // namespace

FaultInjection::FaultInjection() {
  if (const char* n = std::getenv("SOCNAV_FAULT_AFTER_WRITES")) after_ = std::atoll(n);
}

void FaultInjection::count() {
  if (after_ > 0 && ++done_ == after_) _exit(137);
}

JournalContents read_journal(const std::string& path) {
  JournalContents out;
  std::ifstream in = open_journal(path, out.file_bytes);
  read_header(in, path, out);
  if (out.shape.height <= 0 || out.shape.width <= 0 || out.shape.height > 65536 || out.shape.width > 65536) {
    fail(path, "cannot resume: the journal's image shape is damaged");
  }
  const std::uint64_t pair_bytes = bytes_per_pair(out.shape);
  while (out.intact_bytes < out.file_bytes) {
    in.seekg(std::streamoff(out.intact_bytes));
    const std::optional<RecordHeader> r = read_record_header(in, pair_bytes);
    if (!r || !read_record_body(in, *r, out.file_bytes)) break;
    out.records.push_back({std::int64_t(r->pairs), out.intact_bytes});
    out.intact_bytes = std::uint64_t(in.tellg());
  }
  return out;
}

std::vector<unsigned char> read_journal_record(const std::string& path, DatasetShape shape,
                                               const JournalRecord& record) {
  std::uint64_t file_bytes = 0;
  std::ifstream in = open_journal(path, file_bytes);
  in.seekg(std::streamoff(record.offset));
  const std::optional<RecordHeader> r = read_record_header(in, bytes_per_pair(shape));
  std::optional<std::vector<unsigned char>> raw;
  if (r) raw = read_record_body(in, *r, file_bytes);
  if (!raw) fail(path, "cannot resume: the journal record at byte " + std::to_string(record.offset) + " changed");
  return std::move(*raw);
}

JournalWriter JournalWriter::create(const std::string& path, DatasetShape shape, const Attributes& attributes,
                                    FaultInjection* faults) {
  JournalWriter w;
  w.path_ = path;
  w.faults_ = faults;
  w.fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (w.fd_ < 0) fail(path, "cannot create: " + std::string(std::strerror(errno)));
  const std::vector<unsigned char> header = header_bytes(shape, attributes);
  w.write_all(header.data(), header.size());
  w.sync();
  return w;
}

JournalWriter JournalWriter::reopen(const std::string& path, const JournalContents& contents, FaultInjection* faults) {
  JournalWriter w;
  w.path_ = path;
  w.faults_ = faults;
  w.fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (w.fd_ < 0) fail(path, "cannot resume: cannot open the journal: " + std::string(std::strerror(errno)));
  if (::ftruncate(w.fd_, off_t(contents.intact_bytes)) != 0 || ::lseek(w.fd_, 0, SEEK_END) < 0) {
    fail(path, "cannot resume: cannot cut the journal's torn end: " + std::string(std::strerror(errno)));
  }
  w.sync();
  return w;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

JournalWriter::JournalWriter(JournalWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), faults_(other.faults_) {
  other.fd_ = -1;
}

JournalWriter& JournalWriter::operator=(JournalWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    faults_ = other.faults_;
    other.fd_ = -1;
  }
  return *this;
}

void JournalWriter::append(std::int64_t pairs, const std::vector<unsigned char>& raw) {
  uLongf stored_size = compressBound(uLong(raw.size()));
  std::vector<unsigned char> record;
  record.reserve(kRecordHeaderBytes + stored_size);
  put_u32(record, kRecordMagic);
  put_u32(record, std::uint32_t(pairs));
  put_u64(record, raw.size());
  record.resize(kRecordHeaderBytes + stored_size);
  // level 1: the journal lives until the collection ends; the data set itself is deflated harder
  if (compress2(record.data() + kRecordHeaderBytes, &stored_size, raw.data(), uLong(raw.size()), 1) != Z_OK) {
    fail(path_, "cannot compress an episode's pairs");
  }
  record.resize(kRecordHeaderBytes + stored_size);
  std::vector<unsigned char> tail;
  put_u64(tail, stored_size);
  put_u32(tail, crc(raw.data(), raw.size()));
  std::memcpy(record.data() + 16, tail.data(), tail.size());
  tail.clear();
  put_u32(tail, crc(record.data(), 28));
  std::memcpy(record.data() + 28, tail.data(), 4);
  // two writes, so that the fault-injection hook can cut a record in the middle
  const std::size_t half = record.size() / 2;
  write_all(record.data(), half);
  write_all(record.data() + half, record.size() - half);
  sync();
}

void JournalWriter::write_all(const unsigned char* bytes, std::size_t size) {
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd_, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path_, "cannot write the collection journal: " + std::string(std::strerror(n < 0 ? errno : ENOSPC)));
    done += std::size_t(n);
  }
  if (faults_) faults_->count();
}

void JournalWriter::sync() {
  if (::fdatasync(fd_) != 0) fail(path_, "cannot sync the collection journal: " + std::string(std::strerror(errno)));
  if (faults_) faults_->count();
}

}  // namespace socnav::data::detail
