// The one table of a joint's motor parameters and of the arm's link parameters, as packs hold
// them (`docs/reference/formats.md#joint-motor-packs`): name, unit, description, the range the
// runtime accepts, and how each is read from and written to the model types.
//
// The pack codecs (motor_parameters.hpp) write and read exactly these fields, the runtime's loader
// refuses a value outside its range, and the formats reference's table is checked against it by a
// test. The ranges are wide enough for any plausible AXO-arm joint (`docs/reference/model.md`
// sections on the joint and the arm), narrow enough to catch a unit slip or a sign error.
#pragma once

#include <array>
#include <limits>
#include <string_view>

#include "axo/models/pack/motor_parameters.hpp"

namespace axo::models {

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

struct MotorParameterInfo {
  const char* name;  ///< the field of `parameters` (or of each joint of an arm pack)
  const char* unit;
  const char* description;
  double lower, upper;  ///< the runtime's range; kNoBound both ways: any finite value
  double (*get)(const JointMotorParameters&);
  void (*set)(JointMotorParameters&, double);
  /// False for the fields that are derived or not separately identifiable (k_f, beta, gamma).
  constexpr bool range_checked() const { return lower > -kNoBound; }
};

inline constexpr std::array<MotorParameterInfo, 9> kJointMotorParameterTable{{
    {"gear_ratio", "–", "N, harmonic drive", 1.0, 500.0,
     [](const JointMotorParameters& p) { return p.motor.gear_ratio; },
     [](JointMotorParameters& p, double v) { p.motor.gear_ratio = v; }},
    {"inertia_motor_side", "kg m²",
     "J, the reference inertia the fit is relative to (an input, not fitted)", 1e-7, 1e-2,
     [](const JointMotorParameters& p) { return p.motor.inertia_motor_side_kg_m2; },
     [](JointMotorParameters& p, double v) { p.motor.inertia_motor_side_kg_m2 = v; }},
    {"k_t", "N m/A", "torque constant (identified relative to J)", 1e-3, 1.0,
     [](const JointMotorParameters& p) { return p.motor.torque_constant_Nm_per_A; },
     [](JointMotorParameters& p, double v) { p.motor.torque_constant_Nm_per_A = v; }},
    {"k_f", "N m/A", "scale of the friction current", -kNoBound, kNoBound,
     [](const JointMotorParameters& p) { return p.k_f_Nm_per_A; },
     [](JointMotorParameters& p, double v) { p.k_f_Nm_per_A = v; }},
    {"beta", "A/(rad/s)", "viscous friction current", -kNoBound, kNoBound,
     [](const JointMotorParameters& p) { return p.friction_current.beta_A_s_per_rad; },
     [](JointMotorParameters& p, double v) { p.friction_current.beta_A_s_per_rad = v; }},
    {"gamma", "A", "Coulomb friction current", -kNoBound, kNoBound,
     [](const JointMotorParameters& p) { return p.friction_current.gamma_A; },
     [](JointMotorParameters& p, double v) { p.friction_current.gamma_A = v; }},
    {"sigma", "s/rad", "slope of the smooth sign function", 1e-4, 100.0,
     [](const JointMotorParameters& p) { return p.motor.friction.sigma_s_per_rad; },
     [](JointMotorParameters& p, double v) {
       p.motor.friction.sigma_s_per_rad = v;
       p.friction_current.sigma_s_per_rad = v;
     }},
    {"viscous_motor_side", "N m s/rad", "b = k_f β", 0.0, 0.1,
     [](const JointMotorParameters& p) { return p.motor.friction.viscous_Nm_s_per_rad; },
     [](JointMotorParameters& p, double v) { p.motor.friction.viscous_Nm_s_per_rad = v; }},
    {"coulomb_motor_side", "N m", "τ_c = k_f γ", 0.0, 5.0,
     [](const JointMotorParameters& p) { return p.motor.friction.coulomb_Nm; },
     [](JointMotorParameters& p, double v) { p.motor.friction.coulomb_Nm = v; }},
}};

struct LinkParameterInfo {
  const char* name;  ///< the field of each entry of `parameters.links`
  const char* unit;
  const char* description;
  double lower, upper;
  double Link::*member;
};

inline constexpr std::array<LinkParameterInfo, 4> kLinkParameterTable{{
    {"a", "m", "link length", 0.01, 1.0, &Link::length_m},
    {"m", "kg", "link mass", 0.01, 20.0, &Link::mass_kg},
    {"c", "m", "distance of the centre of mass from the joint", 0.0, 1.0, &Link::com_distance_m},
    {"I", "kg m²", "inertia about the centre of mass", 0.0, 1.0, &Link::inertia_com_kg_m2},
}};

/// Quantities axo-fit-motor estimates about the measurement rather than the joint: packs record
/// them beside the parameters, the runtime does not use them.
struct MeasurementQuantityInfo {
  const char* name;
  const char* unit;
  const char* description;
};

inline constexpr std::array<MeasurementQuantityInfo, 1> kMeasurementQuantityTable{{
    {"current_monitor_time_constant", "s",
     "time constant of the driver's current monitor output (axo/models/current_monitor.hpp)"},
}};

/// `parameters.gravity` [m/s^2] and its range.
inline constexpr double kGravityLower = 9.7, kGravityUpper = 9.9;

/// The unit of a field of a joint-motor or arm pack's parameters by its name ("k_t" -> "N m/A",
/// "gravity" -> "m/s²"), or "" for a field of no unit in the tables (joint, k_f's ratio...).
inline const char* motor_parameter_unit(std::string_view name) {
  for (const MotorParameterInfo& f : kJointMotorParameterTable)
    if (name == f.name) return f.unit;
  for (const LinkParameterInfo& f : kLinkParameterTable)
    if (name == f.name) return f.unit;
  for (const MeasurementQuantityInfo& f : kMeasurementQuantityTable)
    if (name == f.name) return f.unit;
  return name == "gravity" ? "m/s²" : "";
}

}  // namespace axo::models
