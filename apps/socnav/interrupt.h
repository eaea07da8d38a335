#pragma once
// Ctrl-C (SIGINT) and SIGTERM during a long command: the first asks the work to stop at
// its next safe point and says so at once; a second quits at once with exit code 130.

#include <unistd.h>

#include <atomic>
#include <signal.h>
#include <cstring>
#include <string>

namespace socnav::app {

class InterruptGuard {
 public:
  /// `first_notice` is printed (to stderr) on the first signal, e.g. "collect: stopping
  /// after the episode being written (Ctrl-C again to quit at once)".
  explicit InterruptGuard(const std::string& first_notice) {
    state().requests = 0;
    std::strncpy(state().notice, (first_notice + "\n").c_str(), sizeof state().notice - 1);
    struct sigaction action = {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  bool requested() const { return state().requests.load() > 0; }

 private:
  // a signal handler can reach only static storage
  struct State {
    std::atomic<int> requests{0};
    char notice[256] = {};
  };
  static State& state() {
    static State s;
    return s;
  }

  struct sigaction old_int_ = {}, old_term_ = {};

  static void on_signal(int) {
    // only async-signal-safe calls here: write and _exit
    if (state().requests.fetch_add(1) > 0) {
      static const char quit[] = "socnav: interrupted again: quitting now\n";
      (void)!::write(STDERR_FILENO, quit, sizeof quit - 1);
      ::_exit(130);
    }
    (void)!::write(STDERR_FILENO, state().notice, std::strlen(state().notice));
  }
};

}  // namespace socnav::app
