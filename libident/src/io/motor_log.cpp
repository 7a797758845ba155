#include "axo/ident/io/motor_log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/number_text.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/value_checks.hpp"

namespace axo::ident {

const char* to_string(AngleUnit u) { return u == AngleUnit::degrees ? "degrees" : "radians"; }

AngleUnitChoice parse_angle_unit_choice(const std::string& text) {
  if (text == "detect") return AngleUnitChoice::detect;
  if (text == "degrees" || text == "deg") return AngleUnitChoice::degrees;
  if (text == "radians" || text == "rad") return AngleUnitChoice::radians;
  throw std::invalid_argument("angle unit '" + text + "': expected detect, degrees or radians");
}

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

AngleUnit detect_angle_unit(const std::string& path, const std::vector<double>& angle) {
  double max_abs = 0.0;
  double min_step = INFINITY;
  for (std::size_t r = 0; r < angle.size(); ++r) {
    max_abs = std::max(max_abs, std::abs(angle[r]));
    if (r > 0) {
      const double d = std::abs(angle[r] - angle[r - 1]);
      if (d > 1e-9) min_step = std::min(min_step, d);
    }
  }
  if (max_abs > 2.0 * std::numbers::pi + 0.5) return AngleUnit::degrees;
  if (min_step < 0.05) return AngleUnit::radians;
  if (std::isfinite(min_step)) return AngleUnit::degrees;
  throw InputError(path, 0,
                   "cannot tell whether the angle is in degrees or radians (it never moves and "
                   "stays within +-2 pi); give the unit explicitly");
}

}  // namespace

MotorLog read_motor_log(const std::string& path, AngleUnitChoice unit,
                        const MotorLogLimits& limits) {
  // Streamed row by row into the log's own columns (memory: what the log keeps, 40 bytes a row),
  // in the file's units first: the angle's unit may have to be told from the whole column.
  MotorLog log;
  log.path = path;
  std::vector<double>& time_ms = log.time_s;         // milliseconds until scaled below
  std::vector<double>& angle = log.angle_joint_rad;  // the file's unit until scaled below
  const std::size_t rows = estimated_line_count(path);
  for (auto* v : {&time_ms, &angle, &log.velocity_motor_rad_s, &log.current_A}) v->reserve(rows);
  log.line.reserve(rows);
  for_each_numeric_row(path, {kMotorLogColumns.begin(), kMotorLogColumns.end()}, {},
                       [&](long line, const double* v) {
                         check_range(path, line, "velocity", v[2], -limits.max_abs_velocity_rad_s,
                                     limits.max_abs_velocity_rad_s, "rad/s");
                         check_range(path, line, "current", v[3], -limits.max_abs_current_A,
                                     limits.max_abs_current_A, "A");
                         log.line.push_back(line);
                         time_ms.push_back(v[0]);
                         angle.push_back(v[1]);
                         log.velocity_motor_rad_s.push_back(v[2]);
                         log.current_A.push_back(v[3]);
                       });
  log.angle_unit_detected = unit == AngleUnitChoice::detect;
  log.angle_unit = unit == AngleUnitChoice::detect    ? detect_angle_unit(path, angle)
                   : unit == AngleUnitChoice::degrees ? AngleUnit::degrees
                                                      : AngleUnit::radians;
  const double angle_scale = log.angle_unit == AngleUnit::degrees ? kDegToRad : 1.0;
  const double max_abs_angle = log.angle_unit == AngleUnit::degrees
                                   ? limits.max_abs_angle_deg
                                   : limits.max_abs_angle_deg * kDegToRad;
  const char* angle_unit_name = log.angle_unit == AngleUnit::degrees ? "deg" : "rad";
  check_whole_milliseconds(path, log.line, time_ms, "time");
  check_strictly_increasing(path, log.line, time_ms, "time", "ms");
  for (std::size_t r = 0; r < log.line.size(); ++r) {
    check_range(path, log.line[r], "angle", angle[r], -max_abs_angle, max_abs_angle,
                angle_unit_name);
    time_ms[r] *= 1e-3;
    angle[r] *= angle_scale;
  }
  return log;
}

bool looks_unconnected(const MotorLog& log) {
  if (log.size() < 2) return false;
  const auto [amin, amax] =
      std::minmax_element(log.angle_joint_rad.begin(), log.angle_joint_rad.end());
  const auto [vmin, vmax] =
      std::minmax_element(log.velocity_motor_rad_s.begin(), log.velocity_motor_rad_s.end());
  // A connected joint cannot swing its motor by tens of rad/s (a joint speed of tens of deg/s)
  // while its angle stays within a few ADC steps (0.296 deg each).
  return (*amax - *amin) < 1.0 * kDegToRad && (*vmax - *vmin) > 30.0;
}

std::string motor_log_text(const MotorLogRows& rows) {
  std::string out = csv_header(kMotorLogColumns);
  out.reserve(rows.time_ms.size() * 32);
  for (std::size_t k = 0; k < rows.time_ms.size(); ++k) {
    out += std::to_string(rows.time_ms[k]);
    out += ',';
    out += shortest(rows.angle[k]);
    out += ',';
    out += shortest(rows.velocity_rad_s[k]);
    out += ',';
    out += shortest(rows.current_A[k]);
    out += '\n';
  }
  return out;
}

}  // namespace axo::ident
