#include "axo/ident/motor_log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "axo/ident/input_error.hpp"
#include "axo/ident/numeric_csv.hpp"
#include "axo/ident/value_checks.hpp"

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

AngleUnit detect_angle_unit(const NumericTable& t, std::size_t col) {
  double max_abs = 0.0;
  double min_step = INFINITY;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    max_abs = std::max(max_abs, std::abs(t.at(r, col)));
    if (r > 0) {
      const double d = std::abs(t.at(r, col) - t.at(r - 1, col));
      if (d > 1e-9) min_step = std::min(min_step, d);
    }
  }
  if (max_abs > 2.0 * std::numbers::pi + 0.5) return AngleUnit::degrees;
  if (min_step < 0.05) return AngleUnit::radians;
  if (std::isfinite(min_step)) return AngleUnit::degrees;
  throw InputError(t.path, 0,
                   "cannot tell whether the angle is in degrees or radians (it never moves and "
                   "stays within +-2 pi); give the unit explicitly");
}

}  // namespace

MotorLog read_motor_log(const std::string& path, AngleUnitChoice unit,
                        const MotorLogLimits& limits) {
  const NumericTable t = read_numeric_csv(path, {"time", "angle", "velocity", "current"});
  MotorLog log;
  log.path = path;
  log.line = t.line;
  log.angle_unit_detected = unit == AngleUnitChoice::detect;
  log.angle_unit = unit == AngleUnitChoice::detect    ? detect_angle_unit(t, 1)
                   : unit == AngleUnitChoice::degrees ? AngleUnit::degrees
                                                      : AngleUnit::radians;
  const double angle_scale = log.angle_unit == AngleUnit::degrees ? kDegToRad : 1.0;
  const double max_abs_angle = log.angle_unit == AngleUnit::degrees
                                   ? limits.max_abs_angle_deg
                                   : limits.max_abs_angle_deg * kDegToRad;
  const char* angle_unit_name = log.angle_unit == AngleUnit::degrees ? "deg" : "rad";

  const std::size_t n = t.rows();
  log.time_s.reserve(n);
  log.angle_joint_rad.reserve(n);
  log.velocity_motor_rad_s.reserve(n);
  log.current_A.reserve(n);
  std::vector<double> time_ms = t.column(0);
  check_whole_milliseconds(path, t.line, time_ms, "time");
  check_strictly_increasing(path, t.line, time_ms, "time", "ms");
  for (std::size_t r = 0; r < n; ++r) {
    const long line = t.line[r];
    check_range(path, line, "angle", t.at(r, 1), -max_abs_angle, max_abs_angle, angle_unit_name);
    check_range(path, line, "velocity", t.at(r, 2), -limits.max_abs_velocity_rad_s,
                limits.max_abs_velocity_rad_s, "rad/s");
    check_range(path, line, "current", t.at(r, 3), -limits.max_abs_current_A,
                limits.max_abs_current_A, "A");
    log.time_s.push_back(time_ms[r] * 1e-3);
    log.angle_joint_rad.push_back(t.at(r, 1) * angle_scale);
    log.velocity_motor_rad_s.push_back(t.at(r, 2));
    log.current_A.push_back(t.at(r, 3));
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

}  // namespace axo::ident
