// What axo-arm makes the arm do: one value for the program's options and the log's `mode` column.
#pragma once

#include <cstdint>
#include <string_view>

namespace axo::arm {

enum class ArmMode : std::uint8_t { hold, trajectory, admittance, torque };

inline constexpr const char* kArmModeNames[] = {"hold", "trajectory", "admittance", "torque"};

inline constexpr const char* to_string(ArmMode m) { return kArmModeNames[static_cast<int>(m)]; }

/// The mode of a name, or false when there is none.
inline constexpr bool parse_arm_mode(std::string_view name, ArmMode& out) {
  for (int m = 0; m < 4; ++m)
    if (name == kArmModeNames[m]) {
      out = static_cast<ArmMode>(m);
      return true;
    }
  return false;
}

}  // namespace axo::arm
