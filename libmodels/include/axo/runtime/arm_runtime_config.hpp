// Loading parameter packs into the on-arm runtime (FORMATS.md section 5, issue 6).
//
// A loaded configuration is an immutable value: the controller holds a shared pointer to a const
// config and swaps it only between ticks. Loading verifies format, version, kind, checksum and
// that every parameter is finite and physically plausible; any failure throws PackError naming
// the field. The safety limits (safety_limits.hpp) are not part of it.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "axo/models/pack_parameters.hpp"

namespace axo::runtime {

class PackError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ArmRuntimeConfig {
  models::ArmParameters arm;
  models::ArmModel<double> model;  ///< arm.model(), derived once at load, not on every tick
  std::string source;              ///< where it came from, for logs
  std::string checksum;            ///< of the pack(s)
};

using ConfigPtr = std::shared_ptr<const ArmRuntimeConfig>;

/// An `arm` pack.
ConfigPtr load_arm_pack(const nlohmann::json& pack, const std::string& source);

/// Two `joint-motor` packs and the link values (e.g. MODEL.md section 9).
ConfigPtr load_joint_motor_packs(const nlohmann::json& shoulder, const nlohmann::json& elbow,
                                 const models::ArmLinks& links, const std::string& source);

}  // namespace axo::runtime
