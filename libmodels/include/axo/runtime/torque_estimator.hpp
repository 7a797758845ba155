// The on-arm EMG -> elbow torque estimator
// (`docs/reference/model.md#emg-to-muscle-activation`, `causal` mode).
//
// EMG samples arrive with their timestamps at irregular times (Myo over Bluetooth); each one runs
// through the envelope filters of the muscles on its band, designed at the pack's effective rate.
// On every 100 Hz grid instant the latest envelope at or before that instant (zero-order hold)
// feeds libmodels' MuscleTorqueModel: the same code and the same order of operations as the
// offline calibration. Feed samples in time order before asking for a grid instant they precede.
//
// Stale EMG: when no sample has arrived for 100 ms, the estimate ramps linearly to zero over
// 200 ms; it ramps up over 200 ms at the start and once samples return (a soft start). Nothing here
// allocates or throws after construction.
//
// Bad input: a non-finite angle is replaced by the last finite one (a NaN inside the muscle state
// would stay there for good; the soak test found that), and a non-finite model output resets the
// muscle state and gives zero for that step.
#pragma once

#include <array>
#include <optional>

#include "axo/models/emg_chain.hpp"
#include "axo/models/muscle_torque_model.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::runtime {

inline constexpr double kEmgStaleAfter_s = 0.100;
inline constexpr double kEmgRamp_s = 0.200;

class TorqueEstimator {
 public:
  explicit TorqueEstimator(MuscleConfigPtr config);

  /// One EMG sample of band `band` at time t (pods 1..8 at index 0..7, raw int8 counts).
  void push_emg(int band, double t_s, const std::array<int, 8>& pods) noexcept;

  /// The estimate at grid instant t with the joint angles then [deg]; call once per 10 ms.
  double grid_step(double t_s, double elbow_deg, double shoulder_deg) noexcept;

  double psi(std::size_t muscle) const noexcept { return psi_[muscle]; }
  double raw_torque_Nm() const noexcept { return raw_; }  ///< before the stale ramp
  bool stale() const noexcept { return stale_; }
  const models::MuscleTorqueModel& model() const noexcept { return model_; }

 private:
  MuscleConfigPtr cfg_;
  std::array<std::optional<models::EmgEnvelope>, models::kMaxMuscles> envelope_;
  std::array<double, models::kMaxMuscles> psi_{};
  models::MuscleTorqueModel model_;
  std::optional<double> last_emg_s_, last_grid_s_;
  double scale_{0.0};
  double last_elbow_deg_{0.0}, last_shoulder_deg_{0.0};
  double raw_{0.0};
  bool stale_{true};
};

}  // namespace axo::runtime
