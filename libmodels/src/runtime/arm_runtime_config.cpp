#include "axo/runtime/arm_runtime_config.hpp"

#include "axo/models/pack/pack_envelope.hpp"

namespace axo::runtime {

void check_pack_trust(const nlohmann::json& pack, const std::string& source,
                      const PackTrust& trust) {
  // A pack its fitter judged poor (written only with --accept-poor) is not run unless allowed.
  if (!trust.allow_poor && pack.is_object() && pack.contains("quality") &&
      pack["quality"].is_object() && pack["quality"].value("poor", false)) {
    std::string why;
    if (pack["quality"].contains("reasons") && pack["quality"]["reasons"].is_array())
      for (const auto& r : pack["quality"]["reasons"])
        if (r.is_string()) why += (why.empty() ? "" : "; ") + r.get<std::string>();
    throw PackError(source + ": field 'quality': the fitter marked this pack poor (" +
                    (why.empty() ? std::string("no reason recorded") : why) +
                    "); it is not run unless allowed (axo-arm --allow-poor-pack)");
  }
  if (!trust.key) return;
  const models::SignatureStatus st = models::pack_signature_status(pack, trust.key);
  if (st == models::SignatureStatus::valid) return;
  throw PackError(source + ": field 'signature': " + models::to_string(st) +
                  "; this runtime loads only packs signed by key " +
                  models::to_hex(trust.key->data(), 8) + "...");
}

namespace {

/// A joint-motor pack's parameters, in range, for the joint `expected`.
models::JointMotorParameters joint_from(const nlohmann::json& pack, models::JointId expected) {
  models::read_envelope(pack, models::PackKind::joint_motor);
  const models::JointMotorParameters j =
      models::joint_parameters_from_json(models::pack_parameters(pack));
  if (j.joint != expected)
    throw models::FieldError("parameters.joint", std::string("says ") + models::to_string(j.joint));
  models::check_in_range(j, "parameters");
  return j;
}

}  // namespace

ConfigPtr load_arm_pack(const nlohmann::json& pack, const std::string& source,
                        const PackTrust& trust) {
  auto cfg = std::make_shared<ArmRuntimeConfig>();
  cfg->checksum = reading_pack(source, [&] {
    const models::PackEnvelope e = models::read_envelope(pack, models::PackKind::arm);
    (void)models::pack_parameters(pack);  // refused before the trust check, as before
    return e.checksum;
  });
  check_pack_trust(pack, source, trust);
  reading_pack(source, [&] {
    cfg->arm = models::arm_parameters_from_json(models::pack_parameters(pack));
    models::check_in_range(cfg->arm.joint[0], "parameters.joints.shoulder");
    models::check_in_range(cfg->arm.joint[1], "parameters.joints.elbow");
    models::check_in_range(cfg->arm.links, "parameters");
  });
  cfg->model = cfg->arm.model();
  cfg->source = source;
  return cfg;
}

ConfigPtr load_joint_motor_packs(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                 const models::ArmLinks& links, const std::string& source,
                                 const PackTrust& trust) {
  auto cfg = std::make_shared<ArmRuntimeConfig>();
  const std::string from[2] = {source + " (shoulder)", source + " (elbow)"};
  const nlohmann::json* packs[2] = {&shoulder, &elbow};
  for (int k = 0; k < 2; ++k)
    cfg->arm.joint[k] = reading_pack(
        from[k], [&] { return joint_from(*packs[k], static_cast<models::JointId>(k)); });
  for (int k = 0; k < 2; ++k) check_pack_trust(*packs[k], from[k], trust);
  cfg->arm.links = links;
  reading_pack(source, [&] { models::check_in_range(links, "parameters"); });
  cfg->model = cfg->arm.model();
  cfg->source = source;
  cfg->checksum =
      shoulder["checksum"].get<std::string>() + "+" + elbow["checksum"].get<std::string>();
  return cfg;
}

}  // namespace axo::runtime
