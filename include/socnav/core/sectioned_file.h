#pragma once
/// @file
/// Files of named byte sections behind a magic line and a format version, closed by a
/// checksum over everything before it: policy files and checkpoints. The checksum is
/// verified before any section is handed out, so no library's parser ever reads a damaged
/// byte (one changed byte in LibTorch's archive could crash it).
///
///     MAGIC
///     format_version V
///     NAME_bytes N        (per section, in order)
///     N bytes, then a newline
///     checksum HHHHHHHHHHHHHHHH   (FNV-1a 64 of all bytes before this line)

#include <string>
#include <vector>

namespace socnav {

struct FileSection {
  std::string name;
  std::string bytes;
};

/// The bytes of such a file.
std::string sectioned_file(const std::string& magic, int version, const std::vector<FileSection>& sections);

/// What a reader expects and how its errors read: `what` names the kind ("policy file"),
/// `not_this_kind` and `other_version` finish the sentences for a wrong magic line and a
/// version this socnav does not read.
struct SectionedFileKind {
  std::string magic;
  int version = 1;
  std::vector<std::string> sections;
  std::string what;
  std::string not_this_kind;
  std::string other_version;
};

/// The sections of `file` (read from `path`), in the order `kind.sections` names them,
/// after checking the layout and the checksum. Throws socnav::Error naming `path` for a
/// wrong kind, another version, truncation or any changed byte.
std::vector<std::string> read_sectioned_file(const std::string& file, const SectionedFileKind& kind,
                                             const std::string& path);

/// Whether `file` starts like a file of this kind (its magic line).
bool has_magic(const std::string& file, const std::string& magic);

}  // namespace socnav
