#pragma once
// The message a user would see from a call that should fail, or "" when it did not throw.

#include <functional>
#include <string>

#include "socnav/core/error.h"

namespace socnav::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace socnav::testing
