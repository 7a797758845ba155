// The arm pack the refit writes (beside the joint-motor pack of motor_pack.hpp), and the refit's
// printed summary.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/motor/arm_refit.hpp"

namespace axo::ident {

/// `logs`: the screening of each channel (recorded as the pack's `logs`); `joint_packs`: the joint
/// packs the refit started from, each {joint, path, poor} (a refit on a poor one is poor too,
/// pack_quality.hpp).
nlohmann::json arm_pack(const ArmRefitResult& r, const MotorFitConfig& config,
                        const Provenance& provenance,
                        const nlohmann::json& logs = nlohmann::json::array(),
                        const nlohmann::json& joint_packs = nlohmann::json::array());
std::string arm_refit_summary(const ArmRefitResult& r);

}  // namespace axo::ident
