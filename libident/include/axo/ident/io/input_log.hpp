// Input logs of the joint-identification logger (`docs/reference/formats.md#motor-logs`): the
// commands sent to the two ESCON drivers, one row per command period:
//
//   on1,dir1,pwm1,on2,dir2,pwm2        enable (0/1), direction (0/1), PWM duty on an 8-bit scale
//
// The current reference a PWM value encodes depends on each driver's configuration, so the mapping
// is a separate value (CurrentCommandMapping), not part of the record.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace axo::ident {

/// The header of an input log, the columns the reader asks for and the writer writes.
inline constexpr std::array<const char*, 6> kInputLogColumns{"on1", "dir1", "pwm1",
                                                             "on2", "dir2", "pwm2"};

struct DriverCommand {
  bool enabled{false};
  bool positive{true};  ///< dir = 1
  double pwm{0.0};      ///< 0..255
};

struct InputLog {
  std::string path;
  std::vector<long> line;
  std::vector<std::array<DriverCommand, 2>> command;  ///< [row][channel 0 = motor1, 1 = motor2]
  std::size_t size() const { return command.size(); }
};

InputLog read_input_log(const std::string& path);

/// i_ref = +-(offset + gain (pwm - 25) / 205) for pwm >= 25 (the driver's 10-90 % set-value band is
/// PWM 25..230), sign from dir, zero below 25 or when disabled (data README,
/// `docs/reference/formats.md#motor-logs`).
struct CurrentCommandMapping {
  double gain_A{1.0};
  double offset_A{0.0};
};

double current_reference_A(const DriverCommand& c, const CurrentCommandMapping& m);

/// The PWM that encodes a current reference (the inverse, rounded to the 8-bit scale).
DriverCommand encode_current_reference(double current_A, const CurrentCommandMapping& m);

/// The text of an input log of these rows (shortest round-trip PWM values).
std::string input_log_text(const std::vector<std::array<DriverCommand, 2>>& rows);

}  // namespace axo::ident
