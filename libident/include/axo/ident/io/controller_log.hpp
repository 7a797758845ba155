// Controller logs, in either of the two formats a controller of the AXO-arm writes:
//
// - the thesis's (`docs/reference/formats.md#controller-logs`, appendix E.3): one measurement
// answer per row, the 19
//   integers `<time ms>, [<id>,<theta_d>,<dtheta_d>,<int e>,<theta>,<dtheta>,<i>,<pwm>,<dir>] x 2`
//   (shoulder id 0, then elbow id 1; angles rad, velocities rad/s (joint side), current A, each
//   x100 and truncated), with or without the `$,` prefix of the serial answer (or the thesis text's
//   `S,`), no header. Read back into SI. axo-arm --e3-log writes this format too.
// - axo-arm's own lossless log (libmodels axo/arm/arm_log_format.hpp): `# axo-arm-log 2` (or 1), a
// column
//   header, one row per control tick; `#` lines are events. Every field is kept in `records`, and
//   the common fields fill `joint` as well (the current there is the one commanded).
//
// Both are read strictly: file, line and problem for a short or long row, a non-integer, an id
// out of order, time not increasing.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "axo/arm/arm_log_format.hpp"

namespace axo::ident {

struct ControllerJointSample {
  int id{};
  double theta_ref_rad{};
  double dtheta_ref_rad_s{};
  double integral_error_rad_s{};
  double theta_rad{};
  double dtheta_rad_s{};
  double current_A{};
  double pwm{};
  int dir{};
};

enum class ControllerLogFormat { thesis, axo_arm };

struct ControllerLog {
  std::string path;
  ControllerLogFormat format{ControllerLogFormat::thesis};
  std::vector<long> line;
  std::vector<double> time_s;
  std::vector<std::array<ControllerJointSample, 2>> joint;  ///< [row][0 shoulder, 1 elbow]
  std::vector<arm::ArmLogRecord> records;                   ///< axo-arm logs: every field
  std::vector<std::string> events;                          ///< axo-arm logs: the '#' lines
  std::size_t size() const { return time_s.size(); }
};

ControllerLog read_controller_log(const std::string& path);

}  // namespace axo::ident
