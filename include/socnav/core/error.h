#pragma once
/// @file
/// The one exception type socnav throws for recoverable problems: bad configuration,
/// bad files, bad input. `apps/socnav` turns it into a one-line message and exit code 2.

#include <stdexcept>
#include <string>

namespace socnav {

/// `message` with every control character but newline and tab written as \xNN: a NUL
/// from a user's value would otherwise end the message where `what()` is printed.
std::string printable_message(const std::string& message);

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(printable_message(message)) {}
};

}  // namespace socnav

namespace socnav {

/// The user interrupted the work (Ctrl-C or SIGTERM) and it stopped cleanly;
/// `apps/socnav` exits with 130, the shell's convention for an interrupted command.
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& message) : Error(message) {}
};

}  // namespace socnav
