// Writing lab logs in exactly the `docs/reference/formats.md#motor-logs` formats (the simulator's
// output). Numbers are printed in their shortest round-trip form, as the real logger's Python side
// did.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "axo/ident/io/input_log.hpp"

namespace axo::ident {

/// Rows of a motor log in file units: ms, degree (or radian), rad/s, A.
struct MotorLogRows {
  std::vector<long> time_ms;
  std::vector<double> angle;
  std::vector<double> velocity_rad_s;
  std::vector<double> current_A;
};

std::string motor_log_text(const MotorLogRows& rows);
std::string input_log_text(const std::vector<std::array<DriverCommand, 2>>& rows);

/// Shortest decimal that reads back as exactly v.
std::string shortest(double v);

}  // namespace axo::ident
