// The safety limits of the AXO-arm (`docs/reference/model.md#the-on-arm-controller`, thesis 3.2.5
// and 15.2), compiled in.
//
// They do not come from a pack and no pack can raise them: joint ranges of motion, the output
// torque limits (the lower of the ISO/TS 15066 contact limit and the motor's continuous torque
// through the gear at efficiency 0.8), the drivers' current limits, and which bad reading of a
// joint stops the arm (check_joint_reading: the one place that decides it).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace axo::runtime {

struct JointSafetyLimits {
  double min_angle_rad, max_angle_rad;
  double max_output_torque_Nm;  ///< min(ISO/TS 15066, motor continuous x efficiency x N)
  double max_current_A;         ///< the driver's limit (ESCON configuration, appendix A)
};

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// Index 0 shoulder, 1 elbow.
inline constexpr std::array<JointSafetyLimits, 2> kSafetyLimits{{
    {-60.0 * kDeg, 180.0 * kDeg, 12.76, 2.0},  // shoulder: min(49.5, 0.319 x 0.8 x 50)
    {0.0 * kDeg, 150.0 * kDeg, 5.36, 0.95},    // elbow: min(36.32, 0.134 x 0.8 x 50)
}};

/// Each joint's current clamped to its driver's limit; a non-finite one becomes zero. The last
/// guard of every link, whatever the controller asked.
inline std::array<double, 2> clamp_to_driver_limits(const std::array<double, 2>& current_A) {
  std::array<double, 2> out{};
  for (int j = 0; j < 2; ++j) {
    const double lim = kSafetyLimits[j].max_current_A, i = current_A[j];
    out[j] = !std::isfinite(i) ? 0.0 : std::clamp(i, -lim, lim);
  }
  return out;
}

/// The largest current command allowed for a joint with torque constant k_t and gear ratio N:
/// the driver's limit, or the current that would exceed the output torque limit, if lower.
inline double max_current_command_A(int joint, double k_t_Nm_per_A, double gear_ratio) {
  const JointSafetyLimits& l = kSafetyLimits[joint];
  const double torque_bound = l.max_output_torque_Nm / (gear_ratio * k_t_Nm_per_A);
  return torque_bound < l.max_current_A ? torque_bound : l.max_current_A;
}

/// The fastest a joint can turn: a reading beyond it is a sensor fault, not a motion.
inline constexpr double kMaxJointSpeed_rad_s = 20.0;

/// One joint's reading as the link delivered it: the physical values and the raw ADC counts of
/// the velocity and current channels with their full scale (a count at 0 or at full scale is a
/// channel at its rail: a cut wire or a saturated monitor).
struct RawJointReading {
  double theta_rad{}, dtheta_rad_s{}, current_A{};
  int velocity_counts{}, current_counts{};
  int adc_full_scale{};  ///< the ADC's largest count (1023 on the ESCON board)
};

/// Why a reading stops the arm; `none` when it may be used.
enum class ReadingFault { none, non_finite, out_of_range, beyond_joint_range };

struct ReadingVerdict {
  ReadingFault fault{ReadingFault::none};
  std::string why;  ///< in words, naming the joint and the value; empty when none
};

/// The checks every reading passes before the controller sees it, in this order:
/// - any value not finite: non_finite;
/// - the velocity or current channel at its ADC's rail (0 or full scale), or a speed beyond
///   kMaxJointSpeed_rad_s: out_of_range;
/// - the angle outside the joint's range of motion (kSafetyLimits) by more than
///   `range_tolerance_rad` (the sensor's noise at the end stops): beyond_joint_range.
/// `joint` is 0 (shoulder) or 1 (elbow).
ReadingVerdict check_joint_reading(int joint, const RawJointReading& reading,
                                   double range_tolerance_rad);

}  // namespace axo::runtime
