// Absolute deadlines on CLOCK_MONOTONIC for loops paced with clock_nanosleep(TIMER_ABSTIME): a
// loop that adds its period to the last deadline (not to "now") keeps its rate without drift.
#pragma once

#include <time.h>

namespace axo::arm {

inline void add_nanoseconds(timespec& t, long ns) noexcept {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

/// a - b [us].
inline double microseconds_between(const timespec& a, const timespec& b) noexcept {
  return static_cast<double>(a.tv_sec - b.tv_sec) * 1e6 +
         static_cast<double>(a.tv_nsec - b.tv_nsec) * 1e-3;
}

}  // namespace axo::arm
