#include "socnav/core/output.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "socnav/core/error.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

std::string read_pid(const std::string& path) {
  std::ifstream in(path);
  std::string pid;
  in >> pid;
  return pid.empty() ? "unknown" : pid;
}

/// Removes the temporaries a killed writer left (`NAME.tmp.PID`, write_file_atomically's)
/// in `folder` whose name starts with `prefix`, when that process is gone: the lock now
/// held says no other socnav writes there, and a live process's file is kept all the same.
void remove_stale_temporaries(const fs::path& folder, const std::string& prefix) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder.empty() ? fs::path(".") : folder, ec)) {
    const std::string name = entry.path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(at + 5);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = pid_t(std::stol(digits));
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;
    fs::remove(entry.path(), ec);
  }
}

}  // namespace

OutputLock::OutputLock(const std::string& target, Target kind)
    : lock_path_(kind == Target::Folder ? (fs::path(target) / ".lock").string() : target + ".lock") {
  std::error_code ec;
  const fs::path parent = fs::path(lock_path_).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw Error(target + ": cannot create folder " + parent.string() + ": " + ec.message());
  // The lock file may be removed by the previous holder between our open and our flock:
  // retry until the locked file is the one the path names.
  for (;;) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(target + ": cannot create the lock file " + lock_path_ + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK) {
        throw Error(target + " is being written by another process (pid " + read_pid(lock_path_) +
                    "): wait for it to finish, or choose another output");
      }
      throw Error(target + ": cannot lock " + lock_path_ + ": " + std::strerror(err));
    }
    struct stat held {
    }, named{};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      break;
    }
    ::close(fd_);
    fd_ = -1;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::write(fd_, pid.data(), pid.size()) != ssize_t(pid.size())) {
    // the pid is only for the other writer's message; the lock itself is held
  }
  if (kind == Target::Folder) {
    remove_stale_temporaries(target, "");
  } else {
    remove_stale_temporaries(fs::path(target).parent_path(), fs::path(target).filename().string() + ".tmp.");
  }
}

OutputLock::OutputLock(OutputLock&& other) noexcept : lock_path_(std::move(other.lock_path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // unlink while still holding the lock, so no one can lock the old file and believe it current
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

void check_output_file(const std::string& path) {
  if (path.empty()) throw Error("the output file name is empty");
  if (path.back() == '/') throw Error(path + ": is a folder name; give a file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder; give a file name");
  for (fs::path p = fs::path(path).parent_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec)) throw Error(path + ": " + p.string() + " is a file, not a folder");
      break;
    }
    if (p == p.parent_path()) break;
  }
}

void check_output_folder(const std::string& path) {
  if (path.empty()) throw Error("the output folder name is empty");
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec)) throw Error(path + ": is a file; give a folder name");
  for (fs::path p = fs::path(path).parent_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec)) throw Error(path + ": " + p.string() + " is a file, not a folder");
      break;
    }
    if (p == p.parent_path()) break;
  }
}

void refuse_to_replace(const std::string& path, const std::string& what_is_there, bool force) {
  std::error_code ec;
  if (force || !fs::exists(path, ec)) return;
  throw Error(path + " already exists (" + what_is_there + "): add --force to replace it, or choose another output");
}

std::string list_folder(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return "";
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(path, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == ".lock" || name.find(".tmp.") != std::string::npos) continue;
    names.insert(name);
  }
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void prepare_run_folder(const std::string& dir, const std::vector<std::string>& run_files, bool resume, bool force) {
  const bool checkpoint = fs::exists(fs::path(dir) / "last.pt");
  if (resume) {
    if (checkpoint) return;
    throw Error(dir + (run_files.empty() ? ": has no run to resume (no last.pt)"
                                         : ": the run there stopped before its first checkpoint (no last.pt): add "
                                           "--force instead of --resume to start it over"));
  }
  if (run_files.empty()) return;
  if (!force) {
    throw Error(dir + " already holds a run (" + list_folder(dir) + "): " +
                (checkpoint ? "add --resume to continue it, --force to start over"
                            : "it stopped before its first checkpoint; add --force to start over") +
                ", or choose another --out");
  }
  for (const std::string& f : run_files) fs::remove_all(f);
}

OutputLock open_run_folder(const std::string& dir,
                           const std::function<std::vector<std::string>(const std::string&)>& run_files_in,
                           bool resume, bool force) {
  if (resume && force) throw Error("--resume and --force exclude each other: continue the run, or start over");
  check_output_folder(dir);
  OutputLock lock(dir, OutputLock::Target::Folder);
  prepare_run_folder(dir, run_files_in(dir), resume, force);
  return lock;
}

void check_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not " + what);
  if (!fs::exists(path, ec)) throw Error(path + ": no such file (" + what + ")");
}

}  // namespace socnav
