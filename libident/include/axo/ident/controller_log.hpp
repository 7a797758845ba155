// The on-arm controller's measurement message (FORMATS.md section 2, thesis appendix E.3): one line
// per request, 20 comma-separated fields, no header:
//
//   S,<time ms>, then per joint (shoulder, elbow): <id>,<theta_d>,<dtheta_d>,<int e>,<theta>,
//   <dtheta>,<i>,<pwm>,<dir>
//
// Angles rad, velocities rad/s (joint side), current A, each x100 and truncated; read back into SI.
#pragma once

#include <array>
#include <string>
#include <vector>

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

struct ControllerLog {
  std::string path;
  std::vector<long> line;
  std::vector<double> time_s;
  std::vector<std::array<ControllerJointSample, 2>> joint;  ///< [row][0 shoulder, 1 elbow]
  std::size_t size() const { return time_s.size(); }
};

ControllerLog read_controller_log(const std::string& path);

}  // namespace axo::ident
