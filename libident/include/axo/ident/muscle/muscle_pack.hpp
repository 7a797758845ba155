// The `muscle` pack a calibration writes (`docs/reference/formats.md#packs`): the best start's
// parameters, which of them sit on a bound, the alignment used per exercise, fit and validation
// NMSE per exercise and pooled, the optimizer's convergence history, the spread of the starts, and
// provenance.
#pragma once

#include <nlohmann/json.hpp>

#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"

namespace axo::ident {

nlohmann::json muscle_pack(const ReferenceMuscleObjective& problem, const CalibrationRun& run,
                           const CalibrationRunSettings& settings, const Provenance& provenance);

}  // namespace axo::ident
