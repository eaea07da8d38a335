#include "socnav/core/sectioned_file.h"

#include <cinttypes>
#include <cstdint>
#include <cstdio>

#include "socnav/core/error.h"

namespace socnav {
namespace {

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ std::uint8_t(data[i])) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t h) {
  char text[20];
  std::snprintf(text, sizeof text, "%016" PRIx64, h);
  return text;
}

/// Reads the lines and sections of one file, each error naming it and its kind.
class Cursor {
 public:
  Cursor(const std::string& file, const std::string& what, const std::string& path)
      : file_(file), what_(what), path_(path) {}

  /// "<key> <value>\n" at the cursor: the value.
  std::string line(const std::string& key) {
    const std::size_t end = file_.find('\n', pos_);
    const std::string text = end == std::string::npos ? file_.substr(pos_) : file_.substr(pos_, end - pos_);
    if (end == std::string::npos || text.rfind(key + " ", 0) != 0) {
      throw fail("is truncated or corrupt (no '" + key + "' line where expected)");
    }
    pos_ = end + 1;
    return text.substr(key.size() + 1);
  }

  std::size_t size(const std::string& key) {
    const std::string text = line(key);
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 15) {
      throw fail("is corrupt ('" + key + " " + text + "' is not a byte count)");
    }
    return std::size_t(std::stoull(text));
  }

  /// `count` bytes and the newline after them.
  std::string bytes(std::size_t count, const std::string& name) {
    if (file_.size() < pos_ + 1 || file_.size() - pos_ - 1 < count) throw fail("is truncated (in its " + name + ")");
    std::string out = file_.substr(pos_, count);
    pos_ += count;
    if (file_[pos_] != '\n') throw fail("is corrupt (after its " + name + ")");
    ++pos_;
    return out;
  }

  std::size_t position() const { return pos_; }
  void skip(std::size_t n) { pos_ += n; }
  Error fail(const std::string& message) const { return Error(path_ + ": " + what_ + " " + message); }

 private:
  const std::string& file_;
  const std::string& what_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

}  // namespace

bool has_magic(const std::string& file, const std::string& magic) {
  return file.compare(0, magic.size() + 1, magic + "\n") == 0;
}

std::string sectioned_file(const std::string& magic, int version, const std::vector<FileSection>& sections) {
  std::string file = magic + "\nformat_version " + std::to_string(version) + "\n";
  for (const FileSection& s : sections) {
    file += s.name + "_bytes " + std::to_string(s.bytes.size()) + "\n";
    file += s.bytes;
    file += "\n";
  }
  return file + "checksum " + hex(fnv1a(file.data(), file.size())) + "\n";
}

std::vector<std::string> read_sectioned_file(const std::string& file, const SectionedFileKind& kind,
                                             const std::string& path) {
  // the magic and the version first: a later version may lay out the rest differently
  if (!has_magic(file, kind.magic)) throw Error(path + ": " + kind.not_this_kind);
  Cursor c(file, kind.what, path);
  c.skip(kind.magic.size() + 1);
  const std::string version = c.line("format_version");
  if (version != std::to_string(kind.version)) {
    throw Error(path + ": " + kind.what + " format version " + version + ", this socnav reads version " +
                std::to_string(kind.version) + " (" + kind.other_version + ")");
  }
  std::vector<std::string> sections;
  for (const std::string& name : kind.sections) sections.push_back(c.bytes(c.size(name + "_bytes"), name));
  const std::size_t checked = c.position();
  const std::string checksum = c.line("checksum");
  const std::string expected = hex(fnv1a(file.data(), checked));
  if (checksum != expected) {
    throw c.fail("is corrupt (checksum " + checksum + ", its content gives " + expected + ")");
  }
  if (c.position() != file.size()) throw c.fail("is corrupt (bytes after its checksum)");
  return sections;
}

}  // namespace socnav
