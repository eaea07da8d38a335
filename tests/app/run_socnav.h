#pragma once
// Runs the socnav binary as a user would, capturing what it prints.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <string>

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
