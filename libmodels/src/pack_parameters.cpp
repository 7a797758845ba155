#include "axo/models/pack_parameters.hpp"

#include <cmath>
#include <stdexcept>

namespace axo::models {

JointMotorParameters joint_parameters_from_dynamics(JointId joint, const JointMotor<double>& motor,
                                                    double k_f_Nm_per_A) {
  JointMotorParameters p;
  p.joint = joint;
  p.motor = motor;
  p.k_f_Nm_per_A = k_f_Nm_per_A;
  p.friction_current = {motor.friction.viscous_Nm_s_per_rad / k_f_Nm_per_A,
                        motor.friction.coulomb_Nm / k_f_Nm_per_A, motor.friction.sigma_s_per_rad};
  return p;
}

ArmModel<double> ArmParameters::model() const {
  ArmModel<double> a;
  a.links = links;
  a.joints = {joint[0].motor, joint[1].motor};
  return a;
}

JointId parse_joint_id(const std::string& text) {
  if (text == "shoulder") return JointId::shoulder;
  if (text == "elbow") return JointId::elbow;
  throw std::invalid_argument("joint '" + text + "': expected shoulder or elbow");
}

nlohmann::json to_json(const JointMotorParameters& p) {
  return {{"joint", to_string(p.joint)},
          {"gear_ratio", p.motor.gear_ratio},
          {"inertia_motor_side", p.motor.inertia_motor_side_kg_m2},
          {"k_t", p.motor.torque_constant_Nm_per_A},
          {"k_f", p.k_f_Nm_per_A},
          {"beta", p.friction_current.beta_A_s_per_rad},
          {"gamma", p.friction_current.gamma_A},
          {"sigma", p.motor.friction.sigma_s_per_rad},
          {"viscous_motor_side", p.motor.friction.viscous_Nm_s_per_rad},
          {"coulomb_motor_side", p.motor.friction.coulomb_Nm}};
}

nlohmann::json to_json(const ArmParameters& p) {
  nlohmann::json links = nlohmann::json::array();
  for (const Link& l : p.links.link)
    links.push_back(
        {{"a", l.length_m}, {"m", l.mass_kg}, {"c", l.com_distance_m}, {"I", l.inertia_com_kg_m2}});
  return {{"joints", {{"shoulder", to_json(p.joint[0])}, {"elbow", to_json(p.joint[1])}}},
          {"links", links},
          {"gravity", p.links.gravity_m_s2}};
}

namespace {

const nlohmann::json& field(const nlohmann::json& j, const std::string& where, const char* key) {
  if (!j.is_object()) throw FieldError(where, "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) throw FieldError(where + "." + key, "missing");
  return *it;
}

double number(const nlohmann::json& j, const std::string& where, const char* key) {
  const nlohmann::json& v = field(j, where, key);
  if (!v.is_number()) throw FieldError(where + "." + key, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FieldError(where + "." + key, "not finite");
  return x;
}

}  // namespace

JointMotorParameters joint_parameters_from_json(const nlohmann::json& j, const std::string& where) {
  JointMotorParameters p;
  const nlohmann::json& joint = field(j, where, "joint");
  if (!joint.is_string()) throw FieldError(where + ".joint", "expected a string");
  try {
    p.joint = parse_joint_id(joint.get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw FieldError(where + ".joint", e.what());
  }
  p.motor.gear_ratio = number(j, where, "gear_ratio");
  p.motor.inertia_motor_side_kg_m2 = number(j, where, "inertia_motor_side");
  p.motor.torque_constant_Nm_per_A = number(j, where, "k_t");
  p.k_f_Nm_per_A = number(j, where, "k_f");
  p.friction_current.beta_A_s_per_rad = number(j, where, "beta");
  p.friction_current.gamma_A = number(j, where, "gamma");
  p.friction_current.sigma_s_per_rad = number(j, where, "sigma");
  p.motor.friction = {number(j, where, "viscous_motor_side"),
                      number(j, where, "coulomb_motor_side"), p.friction_current.sigma_s_per_rad};
  return p;
}

ArmParameters arm_parameters_from_json(const nlohmann::json& j, const std::string& where) {
  ArmParameters p;
  const nlohmann::json& joints = field(j, where, "joints");
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    p.joint[k] = joint_parameters_from_json(field(joints, where + ".joints", names[k]),
                                            where + ".joints." + names[k]);
    if (p.joint[k].joint != static_cast<JointId>(k))
      throw FieldError(where + ".joints." + names[k] + ".joint",
                       std::string("says ") + to_string(p.joint[k].joint));
  }
  const nlohmann::json& links = field(j, where, "links");
  if (!links.is_array() || links.size() != 2)
    throw FieldError(where + ".links", "expected an array of two links");
  for (int k = 0; k < 2; ++k) {
    const std::string w = where + ".links[" + std::to_string(k) + "]";
    p.links.link[k] = {number(links[k], w, "a"), number(links[k], w, "m"), number(links[k], w, "c"),
                       number(links[k], w, "I")};
  }
  p.links.gravity_m_s2 = number(j, where, "gravity");
  return p;
}

}  // namespace axo::models
