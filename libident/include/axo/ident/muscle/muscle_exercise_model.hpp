// The offline muscle model of one exercise (`docs/reference/model.md#emg-to-muscle-activation`,
// `causal` mode): the EMG chain over the whole Myo record from zero state, then the 100 Hz grid of
// the Kin-Com samples extended back over the Myo lead-in, each grid instant taking the latest
// envelope at or before it (zero-order hold) into libmodels' MuscleTorqueModel. Before the
// Kin-Com's first sample the elbow angle is held at that sample's. Only the Kin-Com window is
// returned (and scored).
//
// The on-arm TorqueEstimator runs the same steps in the same order on the stream; a test checks
// the two agree to 1e-12.
#pragma once

#include <array>
#include <vector>

#include "axo/models/muscle_torque_model.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::ident {

/// One Myo band's EMG: arrival times [s] and the 8 pods (raw int8 counts).
struct EmgStream {
  std::vector<double> time_s;
  std::vector<std::array<int, 8>> pod;
};

/// The parameter-free half of the model: each muscle's envelope held onto the 100 Hz grid, which
/// starts over the lead-in (window_start grid steps before the Kin-Com's first sample).
struct ExerciseGrid {
  std::vector<std::array<double, models::kMaxMuscles>> psi;
  std::vector<double> elbow_deg;
  std::size_t window_start{};
};

/// channels: (band, pod) per muscle, in model order.
ExerciseGrid exercise_grid(const std::vector<std::pair<int, int>>& channels, double emg_rate_Hz,
                           const std::array<EmgStream, 2>& bands, double kincom_start_s,
                           const std::vector<double>& elbow_deg, double sample_period_s = 0.01);

struct ExerciseModelOutput {
  std::vector<double> torque_Nm;                             ///< one per Kin-Com sample
  std::vector<std::array<double, models::kMaxMuscles>> psi;  ///< per Kin-Com sample and muscle
  std::vector<std::array<double, models::kMaxMuscles>> activation;
};

/// bands[b] is band b's stream (may be empty when no muscle uses it); kincom_start_s is the
/// Kin-Com's first sample on the Myo clock; elbow angles [deg] at 100 Hz from there.
ExerciseModelOutput simulate_exercise_torque(const runtime::MuscleRuntimeConfig& config,
                                             const std::array<EmgStream, 2>& bands,
                                             double kincom_start_s,
                                             const std::vector<double>& elbow_deg,
                                             double shoulder_deg = 0.0);

}  // namespace axo::ident
