// axo-fit-muscle's configuration: configs/fit-muscle.json, compiled in, merged with --config and
// schema-checked: each model's muscles and EMG channels, the geometry, the bounds, the alignment's
// thresholds and the default search's tuned settings.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "axo/ident/muscle/kincom_alignment.hpp"
#include "axo/ident/optim/methods.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/muscle_geometry.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::ident {

/// Which muscles, on which channels (`docs/reference/model.md#the-hill-muscle`: the map is
/// configuration).
struct MuscleModelSetup {
  std::string model;  ///< "2-muscle" or "4-muscle"
  /// `causal` (default, what the runtime runs) or `thesis`: the raw EMG between the Kin-Com's start
  /// and end Fourier-resampled to the Kin-Com's sample count, then filtered at 100 Hz
  /// (`docs/reference/model.md#emg-to-muscle-activation`).
  bool thesis_emg_mode{false};
  std::vector<models::Muscle> muscles;
  std::vector<std::pair<int, int>> channel;  ///< (band, pod) per muscle
  models::MuscleGeometry geometry{models::MuscleGeometry::excursion};
  /// Per parameter, in the order of models::kHillParameterTable; by default the table's bounds.
  std::array<double, models::kHillParameterCount> lower{
      models::hill_bounds(&models::HillParameterInfo::lower)};
  std::array<double, models::kHillParameterCount> upper{
      models::hill_bounds(&models::HillParameterInfo::upper)};
  /// `lower` or `upper` repeated for every muscle: the bounds of a calibration vector.
  std::vector<double> vector_bounds(const std::array<double, models::kHillParameterCount>& b) const;
};

/// Throws std::invalid_argument unless `model` is "2-muscle" or "4-muscle" (the models the
/// configuration defines), in the words every entry point uses.
void check_muscle_model(const std::string& model);

/// The compiled-in defaults (configs/fit-muscle.json).
const char* default_muscle_fit_config_text();

/// axo-fit-muscle's configuration for one model: configs/fit-muscle.json merged with --config.
struct MuscleFitConfig {
  MuscleModelSetup setup;
  AlignmentOptions alignment;
  /// The default search's tuned settings for the model (`search.MODEL`): the CMA-ES's, the
  /// PSO's generations and the polish's. default_calibration_settings() starts from these; their
  /// measured justification is docs/results/calibration-speed.md.
  OptimizerSettings search;
  nlohmann::json source;  ///< the effective configuration (part of a checkpoint's identity)
};

/// configs/fit-muscle.json merged with the user's file (JSON merge patch), for `model`, checked
/// against its schema; throws InputError naming the file and the field on a bad value.
MuscleFitConfig load_muscle_fit_config(const std::string& model, const std::string& user_path = "");

/// The thesis's 2- and 4-muscle models on its channel map,
/// `docs/reference/model.md#calibration-bounds-and-constraints` default bounds (the compiled-in
/// configuration).
MuscleModelSetup thesis_muscle_model(const std::string& model);

}  // namespace axo::ident
