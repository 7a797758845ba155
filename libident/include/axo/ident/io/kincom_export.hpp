// Kin-Com isokinetic dynamometer exports (`docs/reference/formats.md#kin-com-exports`): a "# key:
// value" metadata block, then angle_deg,velocity_deg_s,force_n at a fixed rate with no time column.
//
// Read into SI: elbow angle [rad], velocity [rad/s], pad force [N], and the signed elbow torque
// force x lever arm (positive for flexion, negative for extension).
#pragma once

#include <string>
#include <vector>

namespace axo::ident {

/// The first line of every export and the header of its data, for the reader, the writer and the
/// file-kind detection of axo-inspect.
inline constexpr const char* kKinComFirstLine = "# kincom-export 1";
inline constexpr const char* kKinComColumns = "angle_deg,velocity_deg_s,force_n";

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

/// What an export holds, in its file units (degree, degree/s, N).
struct KinComExportRows {
  std::string subject;
  Exercise exercise{Exercise::flexion};
  std::string mode{"isokinetic"};
  double speed_deg_s{};
  double lever_arm_m{};
  double sample_rate_Hz{100.0};
  std::vector<double> angle_deg, velocity_deg_s, force_N;
};

/// The export's text: angles and velocities to 0.01, forces to 0.1 (the dynamometer's
/// resolution); read_kincom_export reads it back.
std::string kincom_export_text(const KinComExportRows& rows);

}  // namespace axo::ident
