// Kin-Com isokinetic dynamometer exports (`docs/reference/formats.md#kin-com-exports`): a "# key:
// value" metadata block, then angle_deg,velocity_deg_s,force_n at a fixed rate with no time column.
//
// Read into SI: elbow angle [rad], velocity [rad/s], pad force [N], and the signed elbow torque
// force x lever arm (positive for flexion, negative for extension).
#pragma once

#include <string>
#include <vector>

namespace axo::ident {

enum class Exercise { flexion, extension };
const char* to_string(Exercise e);

struct KinComExport {
  std::string path;
  std::string subject;
  Exercise exercise{Exercise::flexion};
  std::string mode;
  double speed_deg_s{};
  double lever_arm_m{};
  double sample_rate_Hz{};
  std::vector<long> line;
  std::vector<double> angle_rad;
  std::vector<double> velocity_rad_s;
  std::vector<double> force_N;
  std::vector<double> torque_Nm;  ///< signed elbow torque
  std::size_t size() const { return angle_rad.size(); }
  double duration_s() const { return static_cast<double>(size()) / sample_rate_Hz; }
};

KinComExport read_kincom_export(const std::string& path);

}  // namespace axo::ident
