#pragma once
/// @file
/// Elapsed wall time for progress lines and timings: a steady clock, never the calendar's.

#include <chrono>

namespace socnav {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double seconds_since(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace socnav
