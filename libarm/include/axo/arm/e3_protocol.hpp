// The reference link of the thesis's two-core controller
// (`docs/reference/formats.md#controller-logs`, thesis appendix E.3): the Linux core sends
// references to the real-time core, which runs the computed torque at 200 Hz with its own,
// compiled-in model and polls nothing back unless asked.
//
//   reference   "R<th1d>,<th2d>,<dth1d>,<dth2d>,E"   x100, truncated, at least 3 digits
//               (a negative value is "-" and three digits: -0.57 rad -> "-057")
//   request     "M"      answer: "$,<time ms>,<shoulder: id,thd,dthd,inte,th,dth,i,pwm,dir>,<elbow:
//   ...>" stop        "S"      drivers off
//
// Joint 1 of the thesis is our shoulder (index 0), joint 2 the elbow. The answer's values are
// x100 and truncated as well. The authors' logs store each answer without its "$," prefix
// (19 integers a row); the same row format serves the runtime's optional e3 log.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace axo::arm {

struct E3JointState {
  int id{};
  double theta_ref_rad{}, dtheta_ref_rad_s{}, integral_error_rad_s{};
  double theta_rad{}, dtheta_rad_s{}, current_A{};
  int pwm{}, dir{};
};

struct E3Measurement {
  long time_ms{};
  std::array<E3JointState, 2> joint{};  ///< 0 shoulder, 1 elbow
};

/// x100 and truncated toward zero, as the authors' program wrote the values.
long e3_scaled(double v);

/// "R157,000,000,000,E\n"? No line end: exactly the text the authors' program sent.
std::string encode_e3_reference(const std::array<double, 2>& theta_rad,
                                const std::array<double, 2>& dtheta_rad_s);
inline constexpr std::string_view kE3Request = "M";
inline constexpr std::string_view kE3Stop = "S";

/// The 19 comma-separated integers of one answer without its prefix (the log row).
std::string encode_e3_row(const E3Measurement& m);

/// Parses an answer line with or without the "$," (or the thesis text's "S,") prefix; on failure
/// returns nullopt and says why in `error`.
std::optional<E3Measurement> parse_e3_measurement(std::string_view line, std::string* error);

}  // namespace axo::arm
