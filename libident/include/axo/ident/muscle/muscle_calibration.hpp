// The muscle calibration problem (`docs/reference/model.md#calibration-bounds-and-constraints`,
// thesis ch. 10): the 13 parameters of each muscle, bounded, under the constraints of
// docs/reference/model.md#calibration-bounds-and-constraints
// (admissible excitation poles, and L_max > L_CE0 + L_ts), minimising the mean squared torque error
// over the Kin-Com windows of all fit exercises pooled.
//
// Everything that does not depend on the parameters is done once when the data are loaded: the
// alignment, the EMG envelopes (at the effective rate pooled over the fit records) and their
// zero-order hold onto the 100 Hz grid. An evaluation then only steps MuscleTorqueModel, the same
// psi -> torque code the runtime runs. Evaluations are pure and thread-safe.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/muscle/kincom_alignment.hpp"
#include "axo/ident/muscle/muscle_fit_config.hpp"
#include "axo/ident/optim/problem.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::ident {

struct CalibrationExercise {
  std::string name;
  bool fit{true};
  Alignment alignment;
  bool offset_from_manifest{false};
  std::vector<std::array<double, models::kMaxMuscles>> psi;  ///< on the grid, lead-in first
  std::vector<double> elbow_deg;                             ///< on the grid
  std::size_t window_start{};                                ///< first Kin-Com sample on the grid
  std::vector<double> torque_Nm;                             ///< measured, Kin-Com window
};

struct CalibrationData {
  MuscleModelSetup setup;
  double emg_rate_Hz{};
  std::vector<CalibrationExercise> exercises;
  std::vector<std::string> warnings;  ///< the session's checks (session_checks.hpp), one line each
};

/// Reads a session, checks it against its recordings (session_checks.hpp), aligns each exercise
/// (or takes its offset_s), runs the envelopes.
CalibrationData load_calibration_data(const std::string& manifest, const MuscleModelSetup& setup,
                                      const AlignmentOptions& alignment = {});

/// A cheaper early objective's data, at most `max_fit_samples` Kin-Com samples (lead-ins kept,
/// validation exercises left out; the same data when they hold no more). With
/// `min_exercise_samples` 0: the first part of every fit exercise, each cut to the same fraction
/// of its window. Otherwise the first k fit exercises, k = max_fit_samples / min_exercise_samples
/// (at least 1, at most all), each cut to its first max_fit_samples / k samples: a few
/// repetitions of the first flexion and extension rather than a sliver of every exercise.
CalibrationData early_calibration_data(const CalibrationData& data, std::size_t max_fit_samples,
                                       std::size_t min_exercise_samples = 0);

/// Sum of the constraint violations of one muscle's (C1, C2, L_max, L_CE0, L_ts); 0 if feasible.
double muscle_constraint_violation(double C1, double C2, double L_max, double L_CE0,
                                   double L_ts) noexcept;
/// The same for one muscle's block of 13 values (models::kHillParameterTable order).
double muscle_constraint_violation(const double* block) noexcept;

class ReferenceMuscleObjective {
 public:
  explicit ReferenceMuscleObjective(const CalibrationData& data) : data_(data) {}
  std::size_t dimension() const { return models::kHillParameterCount * data_.setup.muscles.size(); }
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  /// MSE [N^2 m^2] over the fit exercises pooled, and the constraint violation.
  Evaluation operator()(const std::vector<double>& x) const;
  /// The modelled torque of one exercise's Kin-Com window.
  std::vector<double> torque(const std::vector<double>& x, const CalibrationExercise& e) const;
  /// The runtime configuration (a `muscle` pack's content) for x.
  runtime::MuscleRuntimeConfig config(const std::vector<double>& x) const;
  const CalibrationData& data() const { return data_; }

 private:
  const CalibrationData& data_;
};

/// x for a known configuration (e.g. a truth pack), muscles in the setup's order.
std::vector<double> encode(const runtime::MuscleRuntimeConfig& c, const MuscleModelSetup& setup);

}  // namespace axo::ident
