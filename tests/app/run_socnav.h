#pragma once
// Runs the socnav binary as a user would, capturing what it prints.

#include <sys/wait.h>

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

}  // namespace socnav::testing
