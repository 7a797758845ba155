// What a trajectory may do on the arm, checked whole before anything moves.
//
// A trajectory is played at the control rate: the reference at every tick is the interpolant's
// value, velocity and acceleration there (trajectory_file.hpp). check_trajectory samples it
// exactly as it will be played, every period from its first waypoint to its last, and, for the
// monotone interpolation, also takes each segment's extremes in closed form (the position lies
// between its waypoints, the velocity is quadratic and the acceleration linear in time within a
// segment), so nothing between two ticks escapes. It refuses, naming the time and the joint, a
// reference that leaves the joint's range of motion less the margin, or a speed or an acceleration
// beyond the limits. The limits are configuration (configs/arm-link.json `trajectory_limits`).
#pragma once

#include <array>
#include <string>

#include "axo/arm/trajectory_file.hpp"

namespace axo::arm {

/// Their values are configuration: the defaults are configs/arm-link.json's (arm_link_config.hpp
/// reads them); zero here means nothing is allowed to move.
struct TrajectoryLimits {
  /// The reference must stay this far inside each joint's range of motion [rad].
  double range_margin_rad{0.0};
  std::array<double, 2> max_speed_rad_s{};          ///< per joint, index 0 shoulder
  std::array<double, 2> max_acceleration_rad_s2{};  ///< per joint
};

/// The longest trajectory accepted [s]: an hour (a session on the arm is much shorter; the bound
/// keeps the check's sampling finite).
inline constexpr double kMaxTrajectoryDuration_s = 3600.0;

/// Throws TrajectoryError "SOURCE: at t = 0.512 s the elbow's reference ..." for the first
/// violation (t on the file's own time axis), or for a trajectory longer than the bound above.
void check_trajectory(const JointTrajectory& trajectory, const TrajectoryLimits& limits,
                      double period_s, const std::string& source);

}  // namespace axo::arm
