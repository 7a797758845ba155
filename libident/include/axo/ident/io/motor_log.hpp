// Motor logs of the lab's joint-identification logger (`docs/reference/formats.md#motor-logs`):
//
//   time,angle,velocity,current        ms, joint degree (or radian), motor-side rad/s, A
//
// read into SI units: time in seconds, joint angle in radians. The angle's unit is not written in
// the files (some two-joint logs are in radians); it is given by the caller or detected from the
// ADC step (0.296 deg against about 0.005 rad), and the record says which.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace axo::ident {

/// The header of a motor log, the columns the reader asks for and the writer writes.
inline constexpr std::array<const char*, 4> kMotorLogColumns{"time", "angle", "velocity",
                                                             "current"};

enum class AngleUnit { degrees, radians };
enum class AngleUnitChoice { detect, degrees, radians };

const char* to_string(AngleUnit u);
/// Parses "detect", "degrees"/"deg", "radians"/"rad"; throws std::invalid_argument otherwise.
AngleUnitChoice parse_angle_unit_choice(const std::string& text);

/// Plausibility limits: a value outside is a damaged file, not a measurement.
struct MotorLogLimits {
  double max_abs_velocity_rad_s{400.0};  ///< the ESCON analog output spans about +-314 rad/s
  double max_abs_current_A{10.0};        ///< the ESCON 50/5 analog output spans about +-7.5 A
  double max_abs_angle_deg{360.0};
};

struct MotorLog {
  std::string path;
  std::vector<long> line;                    ///< file line of each sample
  std::vector<double> time_s;                ///< microcontroller clock
  std::vector<double> angle_joint_rad;       ///< joint side
  std::vector<double> velocity_motor_rad_s;  ///< motor side, the driver's 5 Hz "averaged speed"
  std::vector<double> current_A;             ///< armature current
  AngleUnit angle_unit{AngleUnit::degrees};  ///< the unit the file was written in
  bool angle_unit_detected{false};           ///< true when detected rather than given

  std::size_t size() const { return time_s.size(); }
};

MotorLog read_motor_log(const std::string& path, AngleUnitChoice unit = AngleUnitChoice::detect,
                        const MotorLogLimits& limits = {});

/// True when the channel looks like an unconnected driver input: the angle stays within 1 deg while
/// the velocity swings by more than 30 rad/s (the bench logs' motor2, pinned at 204 deg).
bool looks_unconnected(const MotorLog& log);

/// Rows of a motor log in file units: ms, degree (or radian), rad/s, A.
struct MotorLogRows {
  std::vector<long> time_ms;
  std::vector<double> angle;
  std::vector<double> velocity_rad_s;
  std::vector<double> current_A;
};

/// The text of a motor log (numbers in their shortest round-trip form, as the real logger's
/// Python side printed them): what read_motor_log reads back to the very doubles.
std::string motor_log_text(const MotorLogRows& rows);

}  // namespace axo::ident
