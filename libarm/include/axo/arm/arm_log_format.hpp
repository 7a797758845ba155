// The controller log axo-arm writes (one row per control tick), in a lossless text format:
//
//   # axo-arm-log 2
//   t_s,tick,mode,fault,enabled,stale_emg,human_torque_Nm,tick_us,shoulder.theta_rad,...
//   0.005,1,position,none,1,0,0,12.5,0.52359877559829882,...
//
// Every floating-point value is written in its shortest round-trip form (std::to_chars), so reading
// a row back gives the very doubles the controller used; integers (ADC counts, PWM, direction) as
// integers, -1 where a link has no such count (sim, e3). Per joint (shoulder, then elbow): measured
// angle, velocity and current in SI, the raw angle/velocity/current counts, the references, the
// PID's integral, the current commanded and its PWM, direction and enable digit (0: the driver was
// disabled). The column names are arm_log_columns(); the reader (libident's controller_log.hpp) and
// the writer share this header. Version 1 logs (before the enable digit) read too: their rows have
// no `on` columns, and each joint's `on` reads as the row's `enabled`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "axo/arm/arm_mode.hpp"

namespace axo::arm {

inline constexpr std::string_view kArmLogMagicPrefix = "# axo-arm-log ";
inline constexpr int kArmLogVersion = 2;
inline constexpr std::string_view kArmLogMagic = "# axo-arm-log 2";

struct ArmLogJoint {
  double theta_rad{}, dtheta_rad_s{}, current_meas_A{};
  int angle_counts{-1}, velocity_counts{-1}, current_counts{-1};
  double theta_ref_rad{}, dtheta_ref_rad_s{}, ddtheta_ref_rad_s2{};
  double integral_error_rad_s{};  ///< the PID's integral of the angle error
  double current_cmd_A{};
  int pwm{}, dir{};
  int on{};  ///< the enable digit sent: 1 driver enabled, 0 disabled
};

struct ArmLogRecord {
  double t_s{};
  std::int64_t tick{};
  ArmMode mode{ArmMode::hold};
  std::uint8_t fault{};  ///< an arm::StopReason (arm_program.hpp), 0 = none
  bool enabled{}, stale_emg{};
  double human_torque_Nm{}, tick_us{};
  std::array<ArmLogJoint, 2> joint{};  ///< 0 shoulder, 1 elbow
};

/// Names of the fault codes as written in the log ("none", "silence", ...).
const char* fault_name(std::uint8_t code);

/// The column names, in order, of a version (1 or 2; the current one by default).
const std::vector<std::string>& arm_log_columns(int version = kArmLogVersion);
/// The two header lines, each ending in '\n' (of a version, the current one by default).
std::string arm_log_header(int version = kArmLogVersion);
/// Appends one row (ending in '\n') to `out` without reallocating once `out` has the capacity.
void append_arm_log_row(const ArmLogRecord& r, std::string& out);
/// Parses one row of a log of `version`; on failure returns false and says which column in `error`.
bool parse_arm_log_row(std::string_view line, ArmLogRecord& r, std::string* error,
                       int version = kArmLogVersion);

}  // namespace axo::arm
