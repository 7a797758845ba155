// The codecs of joint-motor and arm packs' `parameters` (`docs/reference/formats.md#packs`): the
// model types to JSON and back. Field names, units and the runtime's physical ranges are the table
// of motor_parameter_table.hpp; values are SI, motor side unless named otherwise.
//
// Reading checks presence, type and finiteness of every field and throws FieldError naming the
// field; the physical ranges are checked by the runtime's pack loader (check_in_range below serves
// it).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "axo/models/arm_dynamics.hpp"
#include "axo/models/friction.hpp"
#include "axo/models/joint_motor.hpp"
#include "axo/models/pack/field_error.hpp"

namespace axo::models {

/// Everything a joint-motor pack states about one joint: the dynamics (JointMotor) plus the
/// thesis's non-identifiable split of the friction into k_f x (beta, gamma).
struct JointMotorParameters {
  JointId joint{JointId::elbow};
  JointMotor<double> motor{};
  double k_f_Nm_per_A{};
  FrictionCurrent<double> friction_current{};
};

/// Builds consistent parameters from the dynamics and a chosen k_f: beta = b/k_f, gamma =
/// tau_c/k_f.
JointMotorParameters joint_parameters_from_dynamics(JointId joint, const JointMotor<double>& motor,
                                                    double k_f_Nm_per_A);

struct ArmParameters {
  std::array<JointMotorParameters, 2> joint{};  ///< 0 shoulder, 1 elbow
  ArmLinks links{};
  ArmModel<double> model() const;
};

nlohmann::json to_json(const JointMotorParameters& p);
nlohmann::json to_json(const ArmParameters& p);

JointId parse_joint_id(const std::string& text);  ///< "shoulder" | "elbow"

JointMotorParameters joint_parameters_from_json(const nlohmann::json& j,
                                                const std::string& where = "parameters");
ArmParameters arm_parameters_from_json(const nlohmann::json& j,
                                       const std::string& where = "parameters");

/// Throws FieldError("<where>.<name>") for a parameter outside its table range
/// (motor_parameter_table.hpp): a unit slip (mN m, g cm^2) or a sign error.
void check_in_range(const JointMotorParameters& p, const std::string& where);
void check_in_range(const ArmLinks& links, const std::string& where);

}  // namespace axo::models
