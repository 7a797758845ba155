#include "axo/models/pack/motor_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "axo/models/pack/motor_parameter_table.hpp"
#include "json_fields.hpp"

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
  nlohmann::json j = {{"joint", to_string(p.joint)}};
  for (const MotorParameterInfo& f : kJointMotorParameterTable) j[f.name] = f.get(p);
  return j;
}

nlohmann::json to_json(const ArmParameters& p) {
  nlohmann::json links = nlohmann::json::array();
  for (const Link& l : p.links.link) {
    nlohmann::json lj = nlohmann::json::object();
    for (const LinkParameterInfo& f : kLinkParameterTable) lj[f.name] = l.*f.member;
    links.push_back(lj);
  }
  return {{"joints", {{"shoulder", to_json(p.joint[0])}, {"elbow", to_json(p.joint[1])}}},
          {"links", links},
          {"gravity", p.links.gravity_m_s2}};
}

using detail::member;
using detail::number;

JointMotorParameters joint_parameters_from_json(const nlohmann::json& j, const std::string& where) {
  JointMotorParameters p;
  const std::string joint = detail::text(j, "joint", where + ".joint");
  try {
    p.joint = parse_joint_id(joint);
  } catch (const std::invalid_argument& e) {
    throw FieldError(where + ".joint", e.what());
  }
  for (const MotorParameterInfo& f : kJointMotorParameterTable)
    f.set(p, number(j, f.name, where + "." + f.name));
  return p;
}

ArmParameters arm_parameters_from_json(const nlohmann::json& j, const std::string& where) {
  ArmParameters p;
  const nlohmann::json& joints = member(j, "joints", where + ".joints");
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    p.joint[k] = joint_parameters_from_json(member(joints, names[k], where + ".joints." + names[k]),
                                            where + ".joints." + names[k]);
    if (p.joint[k].joint != static_cast<JointId>(k))
      throw FieldError(where + ".joints." + names[k] + ".joint",
                       std::string("says ") + to_string(p.joint[k].joint));
  }
  const nlohmann::json& links = member(j, "links", where + ".links");
  if (!links.is_array() || links.size() != 2)
    throw FieldError(where + ".links", "expected an array of two links");
  for (int k = 0; k < 2; ++k) {
    const std::string w = where + ".links[" + std::to_string(k) + "]";
    for (const LinkParameterInfo& f : kLinkParameterTable)
      p.links.link[k].*f.member = number(links[k], f.name, w + "." + f.name);
  }
  p.links.gravity_m_s2 = number(j, "gravity", where + ".gravity");
  return p;
}

namespace {

void in_range(const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw FieldError(field, std::to_string(v) + " is outside the physical range [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace

void check_in_range(const JointMotorParameters& p, const std::string& where) {
  for (const MotorParameterInfo& f : kJointMotorParameterTable)
    if (f.range_checked()) in_range(where + "." + f.name, f.get(p), f.lower, f.upper);
}

void check_in_range(const ArmLinks& links, const std::string& where) {
  for (int k = 0; k < 2; ++k)
    for (const LinkParameterInfo& f : kLinkParameterTable)
      in_range(where + ".links[" + std::to_string(k) + "]." + f.name, links.link[k].*f.member,
               f.lower, f.upper);
  in_range(where + ".gravity", links.gravity_m_s2, kGravityLower, kGravityUpper);
}

}  // namespace axo::models
