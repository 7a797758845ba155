// Turning motor fits into parameter packs (`docs/reference/formats.md#packs`) and into the short
// human summary the fitter prints. Parameters at a bound are listed in `at_bound` and carry a null
// standard error; `notes` say what is and is not identifiable.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"

namespace axo::ident {

nlohmann::json scores_json(const Scores& s);
/// {"name": se or null}, and the names at a bound.
void estimates_json(const FitStatistics& st, nlohmann::json& std_error, nlohmann::json& at_bound);

enum class JointFitMethod { two_stage, one_stage };

/// The pack's `parameters` come from `method` (chosen for the reason `why`); both methods'
/// results are recorded, and `logs`, the screening of every log (with its velocity zero).
nlohmann::json joint_motor_pack(const JointFitResult& two_stage,
                                const std::optional<OneStageResult>& one_stage,
                                JointFitMethod method, const std::string& why,
                                const nlohmann::json& logs, const MotorFitConfig& config,
                                const Provenance& provenance);

/// Parameters +- standard error, bound flags and the NMSE table.
std::string joint_fit_summary(const JointFitResult& two_stage,
                              const std::optional<OneStageResult>& one_stage);

}  // namespace axo::ident
