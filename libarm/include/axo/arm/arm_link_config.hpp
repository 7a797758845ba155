// How the ESCON logger board is wired to the arm (configs/arm-link.json,
// `docs/reference/formats.md#the-escon-logger-board-link`).
//
// The board speaks channels, ADC counts and PWM; the controller speaks joints and SI units. This
// configuration is the one place that joins them: which channel drives which joint, the current
// each driver's PWM encodes (+-G (pwm - pwm_zero) / pwm_full_scale A, zero below pwm_zero), which
// direction digit is a positive current, and the sign and zero of each reading. The defaults
// (configs/arm-link.json, compiled in) match the thesis's two-joint logs: channel 1 = elbow,
// channel 2 = shoulder, G = 1 A elbow, 3 A shoulder, dir 1 = positive, angle reading = joint
// angle in degrees, velocity positive with the joint angle, no offsets.
//
// `trajectory_limits` bounds what a --trajectory may ask (trajectory_check.hpp): the margin kept
// inside each joint's range of motion and each joint's speed and acceleration.
//
// `firmware` names the board's protocol generation (escon_protocol.hpp): "late-2016", the default
// and the firmware of the thesis's logs, or "early-2016".
//
// A configuration is read strictly: every field must be present with its type and within its
// range, unknown fields are refused (a typo must not fall back to a default silently), the two
// joints must use different channels. Errors throw LinkConfigError naming the field.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/trajectory_check.hpp"

namespace axo::arm {

class LinkConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointWiring {
  int channel{1};                ///< board channel, 1 or 2
  double current_gain_A{1.0};    ///< G: the current at full scale of the set-value band
  double command_offset_A{0.0};  ///< added to every current command before it is encoded
  int positive_dir{1};           ///< the direction digit that makes a positive current
  double angle_offset_deg{0.0};  ///< joint angle = angle_sign (reading - offset)
  int angle_sign{1};
  int velocity_sign{1};             ///< motor velocity = velocity_sign (reading - offset)
  double velocity_offset_rad_s{0};  ///< the motor-side reading at rest
  int current_sign{1};              ///< measured current = current_sign x reading
};

struct ArmLinkConfig {
  EsconFirmware firmware{EsconFirmware::late_2016};  ///< the board's protocol generation
  int pwm_zero{kEsconPwmZeroBand};
  int pwm_full_scale{205};
  int pwm_max{kEsconPwmTop};
  std::array<JointWiring, 2> joint{};  ///< 0 shoulder, 1 elbow
  /// What a trajectory may ask of each joint (every link, not only the board's).
  TrajectoryLimits trajectory{};
};

/// The compiled-in defaults (configs/arm-link.json as it was at build time).
const nlohmann::json& default_arm_link_json();
/// Checks and converts; `source` names the file in messages.
ArmLinkConfig arm_link_config_from_json(const nlohmann::json& j, const std::string& source);
/// The defaults with `patch` merged over them (RFC 7396), then checked.
ArmLinkConfig arm_link_config_with_patch(const nlohmann::json& patch, const std::string& source);

/// One measurement in SI, joint side for the angle and velocity (the gear ratio divides the
/// motor-side velocity).
struct JointReading {
  double theta_rad{}, dtheta_rad_s{}, current_A{};
};

JointReading convert_counts(const JointWiring& w, const EsconChannelCounts& c, double gear_ratio);
/// The inverse, for a simulated board: the counts (nearest, clipped to the ADC) that read as this
/// joint angle [rad], motor-side velocity [rad/s] and current [A] through the wiring.
EsconChannelCounts encode_counts(const JointWiring& w, long time_ms, double theta_rad,
                                 double motor_velocity_rad_s, double current_A);

/// The command for two joint currents [A] (index 0 shoulder): an enabled joint's driver gets on 1
/// and its current in whole PWM steps rounded toward zero (so the current on the wire is never
/// larger than the one asked for), clamped to +-G(pwm_max - zero)/span; a current below one step
/// is PWM 0 (zero current). A joint not enabled gets on 0, direction 0 and PWM 0.
EsconCommand encode_currents(const ArmLinkConfig& cfg, const std::array<double, 2>& current_A,
                             const std::array<bool, 2>& enable = {true, true});
/// The current a command encodes for each joint [A] (the inverse of encode_currents up to the
/// PWM step): what the drivers are asked for; zero for a disabled driver.
std::array<double, 2> decode_currents(const ArmLinkConfig& cfg, const EsconCommand& c);

}  // namespace axo::arm
