#pragma once
// Runs the socnav binary as a user would, capturing what it prints.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace socnav::testing {

struct CommandRun {
  int exit_code;
  std::string output;  // stdout and stderr together
};

inline CommandRun socnav(const std::string& args) {
  FILE* pipe = popen((std::string(SOCNAV_BINARY) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  return {WEXITSTATUS(pclose(pipe)), out};
}

/// Starts socnav with `args`, its output going to `log`, under a file size limit of
/// `file_size_limit` bytes (ulimit -f: its writes meet it as a full disk, EFBIG), and with
/// `fault_after_writes` > 0 ended by its data set writer after that many writes or syncs
/// (SOCNAV_FAULT_AFTER_WRITES); returns the child's pid.
inline pid_t start_socnav(const std::vector<std::string>& args, const std::string& log,
                          rlim_t file_size_limit = RLIM_INFINITY, int fault_after_writes = 0) {
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit limit{file_size_limit, file_size_limit};
    setrlimit(RLIMIT_FSIZE, &limit);
    if (fault_after_writes > 0) setenv("SOCNAV_FAULT_AFTER_WRITES", std::to_string(fault_after_writes).c_str(), 1);
    FILE* f = std::fopen(log.c_str(), "w");
    dup2(fileno(f), STDOUT_FILENO);
    dup2(fileno(f), STDERR_FILENO);
    std::vector<char*> argv{const_cast<char*>(SOCNAV_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SOCNAV_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

/// socnav with `args` under a file size limit of `limit_bytes`, to its end; a run killed
/// by a signal has exit code 128 + it.
inline CommandRun socnav_under_file_size_limit(const std::vector<std::string>& args, rlim_t limit_bytes) {
  const std::string log =
      (std::filesystem::temp_directory_path() / ("socnav_limited_" + std::to_string(getpid()) + ".log")).string();
  int status = 0;
  waitpid(start_socnav(args, log, limit_bytes), &status, 0);
  std::ostringstream out;
  out << std::ifstream(log).rdbuf();
  std::filesystem::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out.str()};
}

/// socnav with `args`, SIGKILLed after `after` unless it ended first (then, like a run
/// given `fault_after_writes`, to its end); returns the wait status.
inline int socnav_killed(const std::vector<std::string>& args, std::optional<std::chrono::milliseconds> after,
                         int fault_after_writes = 0) {
  const pid_t pid = start_socnav(args, "/dev/null", RLIM_INFINITY, fault_after_writes);
  int status = 0;
  if (after) {
    const auto deadline = std::chrono::steady_clock::now() + *after;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) return status;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
  }
  waitpid(pid, &status, 0);
  return status;
}

/// How many kill-and-resume cycles a test runs: `quick` in `make test`, or
/// SOCNAV_KILL_CYCLES (bench/kill_resume.sh runs the long versions with 100).
inline int kill_cycles(int quick) {
  const char* given = std::getenv("SOCNAV_KILL_CYCLES");
  return given != nullptr && std::atoi(given) > 0 ? std::atoi(given) : quick;
}

/// The run failed as bad input: exit code 2, a message naming `fragment`, in one line.
inline ::testing::AssertionResult failed_as_bad_input(const CommandRun& r, const std::string& fragment) {
  const int max_lines = 1;
  const long lines = std::count(r.output.begin(), r.output.end(), '\n');
  if (r.exit_code != 2 || lines > max_lines || r.output.find(fragment) == std::string::npos) {
    return ::testing::AssertionFailure() << "exit " << r.exit_code << ", " << lines << " lines, expected '" << fragment
                                         << "' in:\n"
                                         << r.output;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace socnav::testing
