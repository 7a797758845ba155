// The `parameters` object of joint-motor and arm packs (`docs/reference/formats.md#packs`), to and
// from the model types. Field names follow `docs/reference/formats.md`; values are SI, motor side
// unless named otherwise.
//
// Reading checks presence, type and finiteness of every field and throws FieldError naming the
// field; physical range checks against `docs/reference/model.md` belong to the runtime's pack
// loader.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "axo/models/arm_dynamics.hpp"
#include "axo/models/friction.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::models {

/// A missing, mistyped or non-finite field: field() is its path ("parameters.joints.elbow.k_t").
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string problem)
      : std::invalid_argument(field + ": " + problem),
        field_(std::move(field)),
        problem_(std::move(problem)) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_, problem_;
};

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

}  // namespace axo::models
