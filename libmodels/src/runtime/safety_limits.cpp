#include "axo/runtime/safety_limits.hpp"

#include <string_view>

namespace axo::runtime {

ReadingVerdict check_joint_reading(int joint, const RawJointReading& r,
                                   double range_tolerance_rad) {
  // Runs every tick: the message (and its allocation) is made only for a reading that fails.
  const std::string_view name = joint == 0 ? "shoulder" : "elbow";
  const JointSafetyLimits& L = kSafetyLimits[joint];
  if (!std::isfinite(r.theta_rad) || !std::isfinite(r.dtheta_rad_s) || !std::isfinite(r.current_A))
    return {ReadingFault::non_finite, std::string(name) + ": a reading is not finite"};
  if (r.velocity_counts == 0 || r.velocity_counts == r.adc_full_scale || r.current_counts == 0 ||
      r.current_counts == r.adc_full_scale || std::abs(r.dtheta_rad_s) > kMaxJointSpeed_rad_s)
    return {ReadingFault::out_of_range, std::string(name) + ": velocity " +
                                            std::to_string(r.dtheta_rad_s) + " rad/s or current " +
                                            std::to_string(r.current_A) +
                                            " A is at the ADC's rail or impossible"};
  if (r.theta_rad < L.min_angle_rad - range_tolerance_rad ||
      r.theta_rad > L.max_angle_rad + range_tolerance_rad)
    return {ReadingFault::beyond_joint_range,
            std::string(name) + ": angle " + std::to_string(r.theta_rad * 180 / std::numbers::pi) +
                " deg is outside its range of motion [" +
                std::to_string(L.min_angle_rad * 180 / std::numbers::pi) + ", " +
                std::to_string(L.max_angle_rad * 180 / std::numbers::pi) + "] deg"};
  return {};
}

}  // namespace axo::runtime
