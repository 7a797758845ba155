// Loading parameter packs into the on-arm runtime (`docs/reference/formats.md#packs`).
//
// A loaded configuration is an immutable value: the controller holds a shared pointer to a const
// config and swaps it only between ticks. Loading verifies format, version, kind, checksum and
// that every parameter is finite and physically plausible; any failure throws PackError naming
// the field. The safety limits (safety_limits.hpp) are not part of it: they are compiled in, and
// no pack can raise them.
//
// Quality: a pack its fitter marked poor (`quality.poor`: validation below the requirement,
// parameters on a bound or not determined) is refused unless the PackTrust allows it.
//
// Trust: with a PackTrust holding a public key, every loader also refuses a pack that is unsigned,
// whose signature does not verify, or that another key signed (pack_signature.hpp); without one,
// signatures are not required.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "axo/models/pack/motor_parameters.hpp"
#include "axo/models/pack/pack_signature.hpp"
#include "axo/runtime/pack_error.hpp"

namespace axo::runtime {

/// Which packs the runtime accepts: any sealed pack (no key), or only packs signed by `key`; and
/// never a pack its fitter marked poor (`quality.poor`, written only with --accept-poor) unless
/// `allow_poor` (axo-arm's --allow-poor-pack).
struct PackTrust {
  std::optional<models::PublicKey> key;
  bool allow_poor{false};
};

/// What the offline tools pass (validation, simulation, priors, Python): any sealed pack, poor ones
/// included. They study packs; only the arm runs them.
inline PackTrust offline_study() { return {std::nullopt, true}; }

/// Throws PackError naming `quality` when the pack is marked poor and `trust` does not allow it,
/// and naming `signature` when `trust` has a key and the pack is not signed by it.
void check_pack_trust(const nlohmann::json& pack, const std::string& source,
                      const PackTrust& trust);

struct ArmRuntimeConfig {
  models::ArmParameters arm;
  models::ArmModel<double> model;  ///< arm.model(), derived once at load, not on every tick
  std::string source;              ///< where it came from, for logs
  std::string checksum;            ///< of the pack(s)
};

using ConfigPtr = std::shared_ptr<const ArmRuntimeConfig>;

/// An `arm` pack.
ConfigPtr load_arm_pack(const nlohmann::json& pack, const std::string& source,
                        const PackTrust& trust = {});

/// Two `joint-motor` packs and the link values (e.g. `docs/reference/model.md#reference-values`).
ConfigPtr load_joint_motor_packs(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                 const models::ArmLinks& links, const std::string& source,
                                 const PackTrust& trust = {});

}  // namespace axo::runtime
