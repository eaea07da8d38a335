#pragma once
/// @file
/// The one set of rules every command follows for what it writes, checked before any work
/// starts: an output is locked for its writer (an OS lock, so a second process is told at
/// once), an existing output is replaced only when asked (`--force`), and a path that
/// cannot be written (a folder where a file is expected) is refused up front.

#include <functional>
#include <string>
#include <vector>

namespace socnav {

/// An exclusive advisory lock (flock) held for the lifetime of the object. The lock file
/// is `<target>.lock` beside a file output, or `<target>/.lock` inside a run folder; it
/// holds the writer's pid and is removed on release. Taking it removes the temporaries a
/// killed writer left there (`NAME.tmp.PID` of a process that is gone).
class OutputLock {
 public:
  enum class Target { File, Folder };

  /// Takes the lock, creating parent folders as needed; throws socnav::Error naming the
  /// target and the other writer's pid when another process holds it.
  OutputLock(const std::string& target, Target kind);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&&) = delete;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_ = -1;
};

/// Throws socnav::Error unless `path` can be written as a file: it must not be a folder,
/// end in '/', or lie under an existing file.
void check_output_file(const std::string& path);

/// Throws socnav::Error unless `path` can be a run folder (absent, or a folder).
void check_output_folder(const std::string& path);

/// Throws socnav::Error when `path` exists and `force` is false, naming what is there
/// (`what_is_there`, e.g. "a data set of 10000 pairs") and how to go on.
void refuse_to_replace(const std::string& path, const std::string& what_is_there, bool force);

/// The files of a run folder, for an error message: "best.pt, metrics.csv" (lock files
/// and temporary files left out); empty when the folder is absent or empty.
std::string list_folder(const std::string& path);

/// Makes `dir` ready for a training run (BC, GAIL). A folder holding `run_files` (another
/// run's files, found by the caller) is refused unless asked to continue it (`resume`,
/// which needs its `last.pt`) or to start over (`force`, which removes those files and
/// nothing else). Every refusal names a flag that works: a run stopped before its first
/// checkpoint can only start over.
void prepare_run_folder(const std::string& dir, const std::vector<std::string>& run_files, bool resume, bool force);

/// How a trainer (BC, GAIL) takes its run folder: `resume` and `force` checked against
/// each other, the folder checked and locked, then prepare_run_folder with the run files
/// `run_files_in(dir)` finds there once the lock is held. The lock is held until the
/// returned object goes.
OutputLock open_run_folder(const std::string& dir,
                           const std::function<std::vector<std::string>(const std::string&)>& run_files_in,
                           bool resume, bool force);

/// A path given as an input file must be a readable regular file; throws naming `what`.
void check_input_file(const std::string& path, const std::string& what);

}  // namespace socnav
