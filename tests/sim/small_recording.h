#pragma once
// A small hand-written recording whose answers are worked out in its comment.

#include <sstream>

#include "socnav/sim/recording.h"

namespace socnav::sim::testing {

// Two people, frames stepping by 10: person 1 walks +x at 0.5 m per frame (1.25 m/s) and is
// not annotated in frame 20; person 2 walks -y at 0.4 m, 0.4 m, then 0.8 m per frame.
inline const char* const kSmall =
    "0\t1\t0.0\t0.0\t9\t9\n"
    "0\t2\t5.0\t4.0\n"
    "10\t1\t0.5\t0.0\n"
    "10\t2\t5.0\t3.6\n"
    "20 2 5.0 3.2\n"
    "30\t1\t1.5\t0.0\n"
    "30\t2\t5.0\t2.4\n"
    "\n"
    "40.0\t1.0\t2.0\t0.0\n";

inline Recording small_recording() {
  std::istringstream in(kSmall);
  return parse_recording(in, "small.txt");
}

}  // namespace socnav::sim::testing
