#include "socnav/core/io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "socnav/core/error.h"

namespace socnav {

void replace_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw Error(path + ": cannot create folder " + target.parent_path().string() + ": " + ec.message());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot replace the file: " + ec.message());
  }
}

namespace {

/// Writes all of `content` to `tmp` and flushes it to the disk; a failure names `path`
/// and the system's reason (a full disk, a file size limit, a read-only folder).
void write_all(const std::string& tmp, const std::string& path, const std::string& content) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path + ": cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw Error(path + ": cannot write: " + std::strerror(error));
    }
    done += std::size_t(n);
  }
  // a full disk may show only here (delayed allocation), and a rename over the old file
  // must not replace it by one whose bytes never reached the disk
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    throw Error(path + ": cannot write: " + std::strerror(error));
  }
  if (::close(fd) != 0) throw Error(path + ": cannot write: " + std::strerror(errno));
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  replace_file_atomically(path, [&](const std::string& tmp) { write_all(tmp, path, content); });
}

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  // an ifstream opens a folder and fails only on the first read, with a cryptic message
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a folder, not a file");
  if (!std::filesystem::exists(path, ec)) throw Error(path + ": no such file");
  // a device or a pipe (/dev/zero) could be read forever
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": is not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read: " + ec.message());
  if (size > max_bytes) {
    throw Error(path + ": is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                " this kind of file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw Error(path + ": cannot read the file");
  return buf.str();
}

}  // namespace socnav
