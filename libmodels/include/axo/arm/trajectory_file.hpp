// A joint trajectory for axo-arm --trajectory: a CSV file with the header
// `time_s,shoulder_rad,elbow_rad` (columns in any order) and one row per waypoint, time strictly
// increasing from any start. The reference at time t is an interpolating cubic B-spline through the
// waypoints (Eigen's unsupported Splines module, parameterised by time), so the velocity and
// acceleration the computed torque needs are its first and second derivatives: continuous, with
// no finite differences of the samples. Before the first waypoint the reference is the first one,
// after the last it holds the last one at rest.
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

class JointTrajectory {
 public:
  /// From waypoints (time_s strictly increasing, index 0 shoulder).
  JointTrajectory(std::vector<double> time_s, std::vector<std::array<double, 2>> theta_rad);
  ~JointTrajectory();
  JointTrajectory(JointTrajectory&&) noexcept;
  JointTrajectory& operator=(JointTrajectory&&) noexcept;

  /// The reference of each joint at t (relative to the file's own time axis).
  std::array<runtime::ReferenceSample, 2> at(double t_s) const noexcept;
  double start_s() const noexcept { return time_.front(); }
  double end_s() const noexcept { return time_.back(); }
  std::array<double, 2> first() const noexcept { return theta_.front(); }

 private:
  struct Spline;
  std::vector<double> time_;
  std::vector<std::array<double, 2>> theta_;
  std::unique_ptr<Spline> spline_;
};

/// Reads and checks a trajectory file; throws TrajectoryError "FILE:LINE: problem".
JointTrajectory read_trajectory_file(const std::string& path);

/// The header the writer writes (the reader takes the columns in any order).
inline constexpr const char* kTrajectoryColumns = "time_s,shoulder_rad,elbow_rad";

/// A trajectory file's text: `rate` waypoints a second of the thesis's bang-bang-jerk motion from
/// the start to the end angles [rad] of both joints over `duration_s`, the last row the end
/// point exactly; times to 0.1 ms, angles to 1e-9 rad.
std::string bang_bang_jerk_trajectory_text(const std::array<double, 2>& shoulder_rad,
                                           const std::array<double, 2>& elbow_rad,
                                           double duration_s, double rate_Hz);

}  // namespace axo::arm
