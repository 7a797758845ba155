#include "axo/runtime/arm_runtime_config.hpp"

#include <cmath>

#include "axo/models/pack.hpp"

namespace axo::runtime {

namespace {

void check_envelope(const nlohmann::json& pack, const std::string& source, const char* kind) {
  if (!pack.is_object()) throw PackError(source + ": not a JSON object");
  if (models::string_field(pack, "format") != models::kPackFormat)
    throw PackError(source + ": field 'format': expected \"axo-pack\"");
  if (!pack.contains("version") || pack["version"] != models::kPackVersion)
    throw PackError(source + ": field 'version': only version 1 is known");
  if (models::string_field(pack, "kind") != kind)
    throw PackError(source + ": field 'kind': expected '" + kind + "', found '" +
                    models::string_field(pack, "kind") + "'");
  if (!pack.contains("checksum") || !pack["checksum"].is_string())
    throw PackError(source + ": field 'checksum': missing");
  if (!models::pack_checksum_matches(pack))
    throw PackError(source + ": field 'checksum': does not match the content");
  if (!pack.contains("parameters")) throw PackError(source + ": field 'parameters': missing");
}

void in_range(const std::string& source, const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw PackError(source + ": field '" + field + "': " + std::to_string(v) +
                    " is outside the physical range [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
}

void check_joint(const std::string& source, const std::string& where,
                 const models::JointMotorParameters& j) {
  // MODEL.md sections 2 and 9; wide enough for any plausible AXO-arm joint, narrow enough to
  // catch a unit slip (mN m, g cm^2) or a sign error.
  in_range(source, where + ".gear_ratio", j.motor.gear_ratio, 1.0, 500.0);
  in_range(source, where + ".inertia_motor_side", j.motor.inertia_motor_side_kg_m2, 1e-7, 1e-2);
  in_range(source, where + ".k_t", j.motor.torque_constant_Nm_per_A, 1e-3, 1.0);
  in_range(source, where + ".viscous_motor_side", j.motor.friction.viscous_Nm_s_per_rad, 0.0, 0.1);
  in_range(source, where + ".coulomb_motor_side", j.motor.friction.coulomb_Nm, 0.0, 5.0);
  in_range(source, where + ".sigma", j.motor.friction.sigma_s_per_rad, 1e-4, 100.0);
}

models::JointMotorParameters joint_from(const nlohmann::json& pack, const std::string& source) {
  check_envelope(pack, source, "joint-motor");
  try {
    return models::joint_parameters_from_json(pack["parameters"]);
  } catch (const models::FieldError& e) {
    throw PackError(source + ": field '" + e.field() + "': " + e.problem());
  }
}

void check_links(const std::string& source, const models::ArmLinks& L) {
  for (int k = 0; k < 2; ++k) {
    const std::string w = "parameters.links[" + std::to_string(k) + "]";
    in_range(source, w + ".a", L.link[k].length_m, 0.01, 1.0);
    in_range(source, w + ".m", L.link[k].mass_kg, 0.01, 20.0);
    in_range(source, w + ".c", L.link[k].com_distance_m, 0.0, 1.0);
    in_range(source, w + ".I", L.link[k].inertia_com_kg_m2, 0.0, 1.0);
  }
  in_range(source, "parameters.gravity", L.gravity_m_s2, 9.7, 9.9);
}

}  // namespace

void check_pack_trust(const nlohmann::json& pack, const std::string& source,
                      const PackTrust& trust) {
  if (!trust.key) return;
  const models::SignatureStatus st = models::pack_signature_status(pack, trust.key);
  if (st == models::SignatureStatus::valid) return;
  throw PackError(source + ": field 'signature': " + models::to_string(st) +
                  "; this runtime loads only packs signed by key " +
                  models::to_hex(trust.key->data(), 8) + "...");
}

namespace {
ConfigPtr load_arm_pack_body(const nlohmann::json& pack, const std::string& source,
                             const PackTrust& trust);
ConfigPtr load_joint_motor_packs_body(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                      const models::ArmLinks& links, const std::string& source,
                                      const PackTrust& trust);
}  // namespace

ConfigPtr load_arm_pack(const nlohmann::json& pack, const std::string& source,
                        const PackTrust& trust) {
  try {
    return load_arm_pack_body(pack, source, trust);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type, say
    throw PackError(source + ": malformed pack: " + e.what());
  }
}

ConfigPtr load_joint_motor_packs(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                 const models::ArmLinks& links, const std::string& source,
                                 const PackTrust& trust) {
  try {
    return load_joint_motor_packs_body(shoulder, elbow, links, source, trust);
  } catch (const nlohmann::json::exception& e) {
    throw PackError(source + ": malformed pack: " + e.what());
  }
}

namespace {
ConfigPtr load_arm_pack_body(const nlohmann::json& pack, const std::string& source,
                             const PackTrust& trust) {
  check_envelope(pack, source, "arm");
  check_pack_trust(pack, source, trust);
  auto cfg = std::make_shared<ArmRuntimeConfig>();
  try {
    cfg->arm = models::arm_parameters_from_json(pack["parameters"]);
  } catch (const models::FieldError& e) {
    throw PackError(source + ": field '" + e.field() + "': " + e.problem());
  }
  check_joint(source, "parameters.joints.shoulder", cfg->arm.joint[0]);
  check_joint(source, "parameters.joints.elbow", cfg->arm.joint[1]);
  check_links(source, cfg->arm.links);
  cfg->model = cfg->arm.model();
  cfg->source = source;
  cfg->checksum = pack["checksum"];
  return cfg;
}

ConfigPtr load_joint_motor_packs_body(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                      const models::ArmLinks& links, const std::string& source,
                                      const PackTrust& trust) {
  auto cfg = std::make_shared<ArmRuntimeConfig>();
  cfg->arm.joint[0] = joint_from(shoulder, source + " (shoulder)");
  cfg->arm.joint[1] = joint_from(elbow, source + " (elbow)");
  check_pack_trust(shoulder, source + " (shoulder)", trust);
  check_pack_trust(elbow, source + " (elbow)", trust);
  const char* names[2] = {"shoulder", "elbow"};
  for (int k = 0; k < 2; ++k) {
    if (cfg->arm.joint[k].joint != static_cast<models::JointId>(k))
      throw PackError(source + " (" + names[k] + "): field 'parameters.joint': says " +
                      models::to_string(cfg->arm.joint[k].joint));
    check_joint(source + " (" + names[k] + ")", "parameters", cfg->arm.joint[k]);
  }
  cfg->arm.links = links;
  check_links(source, links);
  cfg->model = cfg->arm.model();
  cfg->source = source;
  cfg->checksum =
      shoulder["checksum"].get<std::string>() + "+" + elbow["checksum"].get<std::string>();
  return cfg;
}

}  // namespace

}  // namespace axo::runtime
