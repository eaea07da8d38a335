#pragma once
// Ctrl-C (SIGINT) and SIGTERM during a long command: the first asks the work to stop at
// its next safe point and says so at once; a second quits at once with exit code 130.
// Outside a command's guard (start-up, between a pipeline's stages) a signal quits at once
// with 130: every file socnav writes is replaced atomically, so nothing half-written stays.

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
    // a request made under an earlier guard stands (a pipeline's stage that finished
    // despite it): the next safe point stops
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

  bool requested() const { return stop_requested(); }
  /// Whether a signal asked to stop under any guard of this process.
  static bool stop_requested() { return state().requests.load() > 0; }

  /// From the first line of main: signals quit at once (above), and a write beyond a file
  /// size limit (ulimit -f) fails with EFBIG, which is reported, instead of killing the
  /// process with SIGXFSZ.
  static void install_process_handlers() {
    struct sigaction quit = {};
    quit.sa_handler = quit_now;
    sigemptyset(&quit.sa_mask);
    sigaction(SIGINT, &quit, nullptr);
    sigaction(SIGTERM, &quit, nullptr);
    signal(SIGXFSZ, SIG_IGN);
  }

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

  static void quit_now(int) {
    static const char quit[] = "socnav: interrupted: quitting\n";
    (void)!::write(STDERR_FILENO, quit, sizeof quit - 1);
    ::_exit(130);
  }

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
