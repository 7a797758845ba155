// The codec of muscle packs' `parameters` (`docs/reference/formats.md#muscle-packs`): the wearer's
// muscle set (model name, EMG mode and rate, geometry, and per muscle its Myo channel and the 13
// Hill parameters of hill_parameter_table.hpp) to JSON and back.
//
// Reading refuses, with FieldError naming the field: a missing or mistyped field, a muscle or
// geometry that does not exist, a channel off the two bands' 8 pods, a Hill parameter outside the
// table's bounds, L_max <= L_CE0 + L_ts, and excitation poles outside the admissible set of
// thesis 9.2.1. What only the runtime requires (the causal EMG mode, the 100 Hz grid) it checks
// itself (runtime/muscle_runtime_config.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "axo/models/muscle_torque_model.hpp"
#include "axo/models/pack/field_error.hpp"

namespace axo::models {

struct MuscleChannel {
  MuscleSpec spec;
  int band{0};
  int pod{1};  ///< 1..8, the Myo's own numbering
};

struct MuscleSetParameters {
  std::string model;               ///< "2-muscle", "4-muscle", ...
  std::string emg_mode{"causal"};  ///< "causal" (runs online) or "thesis" (whole records)
  double emg_rate_Hz{};
  double torque_rate_Hz{100.0};
  MuscleGeometry geometry{MuscleGeometry::excursion};
  std::vector<MuscleChannel> muscles;
};

/// "excursion" | "pigeon-table".
const char* to_string(MuscleGeometry g);

/// The unit of a muscle pack's set-level field ("emg_rate_hz" -> "Hz"); "" for the text fields
/// (model, emg_mode, geometry). The Hill parameters' units are hill_parameter_table.hpp's.
inline const char* muscle_set_field_unit(std::string_view name) {
  return name == "emg_rate_hz" || name == "torque_rate_hz" ? "Hz" : "";
}

nlohmann::json to_json(const MuscleChannel& m);
nlohmann::json to_json(const MuscleSetParameters& p);

MuscleSetParameters muscle_set_from_json(const nlohmann::json& j,
                                         const std::string& where = "parameters");

}  // namespace axo::models
