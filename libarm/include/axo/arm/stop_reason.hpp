// Why axo-arm stopped, or which fault latched (written in the controller log's `fault` column and
// printed at exit). Every reason other than `none`, `interrupted` and `finished` is a fault:
// zero current on both channels on the tick it is detected, latched, exit 2.
#pragma once

#include <cstdint>

namespace axo::arm {

enum class StopReason : std::uint8_t {
  none = 0,
  finished,            ///< --duration reached or the trajectory (and its settling time) ended
  interrupted,         ///< SIGINT / SIGTERM
  silence,             ///< no complete measurement for 45 ms after the last command
  malformed,           ///< a line the protocol does not allow
  non_finite,          ///< a reading that is not a finite number
  out_of_range,        ///< an impossible reading (ADC rail, velocity beyond 20 rad/s joint side)
  beyond_joint_range,  ///< an angle outside the joint's range of motion
  link_error,          ///< the device failed (read/write error, hang-up)
  signal,              ///< a signal whose default would have killed the process (arm_signals.hpp)
};

inline constexpr const char* kStopReasonNames[] = {
    "none",       "finished",     "interrupted",        "silence",    "malformed",
    "non_finite", "out_of_range", "beyond_joint_range", "link_error", "signal"};

inline constexpr const char* to_string(StopReason r) {
  return kStopReasonNames[static_cast<int>(r)];
}
inline constexpr bool is_fault(StopReason r) {
  return r != StopReason::none && r != StopReason::finished && r != StopReason::interrupted;
}

}  // namespace axo::arm
