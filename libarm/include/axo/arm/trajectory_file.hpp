// A joint trajectory for axo-arm --trajectory: a CSV file with the header
// `time_s,shoulder_rad,elbow_rad` (columns in any order) and one row per waypoint, time strictly
// increasing from any start. The reference at time t interpolates the waypoints, and the velocity
// and acceleration the computed torque needs are the interpolant's first and second derivatives
// (no finite differences of the samples). Two interpolations:
// - `monotone` (the default): the piecewise cubic Hermite interpolant whose slopes are chosen to
//   preserve the waypoints' shape (Fritsch and Carlson's PCHIP, with the one-sided end slopes of
//   Fritsch and Butland): between two waypoints the reference stays between them, so it never
//   overshoots a waypoint, and a flat stretch stays flat. The velocity is continuous; the
//   acceleration is linear within each segment and may jump at a waypoint.
// - `spline`: the interpolating cubic B-spline (Eigen's unsupported Splines module, parameterised
//   by time): continuous acceleration, but it can swing far beyond the waypoints where they turn
//   sharply (a step between two close waypoints).
// Before the first waypoint the reference is the first one, after the last it holds the last one
// at rest. What a trajectory may do when played is trajectory_check.hpp's.
//
// Strict like every reader (`docs/reference/formats.md` preamble): a missing column, a non-number,
// a non-finite value, time not increasing, fewer than two rows, or a waypoint outside the joint's
// range of motion (safety_limits.hpp) is refused with the file, the line and the problem.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "axo/runtime/reference_generators.hpp"

namespace axo::arm {

class TrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Interpolation { monotone, spline };
const char* to_string(Interpolation i);

class JointTrajectory {
 public:
  /// From waypoints (time_s strictly increasing, index 0 shoulder).
  JointTrajectory(std::vector<double> time_s, std::vector<std::array<double, 2>> theta_rad,
                  Interpolation interpolation = Interpolation::monotone);
  ~JointTrajectory();
  JointTrajectory(JointTrajectory&&) noexcept;
  JointTrajectory& operator=(JointTrajectory&&) noexcept;

  /// The reference of each joint at t (relative to the file's own time axis).
  std::array<runtime::ReferenceSample, 2> at(double t_s) const noexcept;
  double start_s() const noexcept { return time_.front(); }
  double end_s() const noexcept { return time_.back(); }
  std::array<double, 2> first() const noexcept { return theta_.front(); }
  Interpolation interpolation() const noexcept { return interpolation_; }
  const std::vector<double>& waypoint_times_s() const noexcept { return time_; }
  const std::vector<std::array<double, 2>>& waypoints_rad() const noexcept { return theta_; }
  /// The monotone interpolant's slope at each waypoint [rad/s] (empty for the spline).
  const std::vector<std::array<double, 2>>& waypoint_slopes_rad_s() const noexcept {
    return slope_;
  }

 private:
  struct Spline;
  std::vector<double> time_;
  std::vector<std::array<double, 2>> theta_;
  Interpolation interpolation_;
  std::vector<std::array<double, 2>> slope_;  ///< monotone: the Hermite slopes
  std::unique_ptr<Spline> spline_;            ///< spline: Eigen's B-spline
};

/// Reads and checks a trajectory file; throws TrajectoryError "FILE:LINE: problem".
JointTrajectory read_trajectory_file(const std::string& path,
                                     Interpolation interpolation = Interpolation::monotone);

/// The header the writer writes (the reader takes the columns in any order).
inline constexpr const char* kTrajectoryColumns = "time_s,shoulder_rad,elbow_rad";

/// A trajectory file's text: `rate` waypoints a second of the thesis's bang-bang-jerk motion from
/// the start to the end angles [rad] of both joints over `duration_s`, the last row the end
/// point exactly; times to 0.1 ms, angles to 1e-9 rad.
std::string bang_bang_jerk_trajectory_text(const std::array<double, 2>& shoulder_rad,
                                           const std::array<double, 2>& elbow_rad,
                                           double duration_s, double rate_Hz);

}  // namespace axo::arm
