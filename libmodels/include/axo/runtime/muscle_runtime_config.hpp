// Loading `muscle` packs into the runtime (`docs/reference/formats.md#packs`). Refused, naming the
// field: an unknown format, version or kind, a bad checksum, an `emg_mode` other than `causal` (the
// thesis mode resamples whole records and cannot run online), a rate the EMG filters cannot run at,
// a parameter outside the search bounds of
// `docs/reference/model.md#calibration-bounds-and-constraints`, L_max <= L_CE0 + L_ts, or
// excitation poles outside the admissible set of thesis 9.2.1.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/models/muscle_torque_model.hpp"
#include "axo/models/pack/muscle_parameters.hpp"
#include "axo/runtime/arm_runtime_config.hpp"

namespace axo::runtime {

using MuscleChannel = models::MuscleChannel;

/// A muscle pack's parameters (muscle_parameters.hpp), checked for the runtime, and where they
/// came from.
struct MuscleRuntimeConfig : models::MuscleSetParameters {
  std::string source, checksum;
};

using MuscleConfigPtr = std::shared_ptr<const MuscleRuntimeConfig>;

MuscleConfigPtr load_muscle_pack(const nlohmann::json& pack, const std::string& source,
                                 const PackTrust& trust = {});

}  // namespace axo::runtime
