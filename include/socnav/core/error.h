#pragma once
/// @file
/// The one exception type socnav throws for recoverable problems: bad configuration,
/// bad files, bad input. `apps/socnav` turns it into a one-line message and exit code 2.

#include <stdexcept>
#include <string>

namespace socnav {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace socnav
