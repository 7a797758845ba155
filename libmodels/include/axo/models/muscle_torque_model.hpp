// Elbow torque from muscle excitations (`docs/reference/model.md#emg-to-muscle-activation`): per
// muscle the excitation filter with delay, the activation, the Hill element and the Pigeon
// geometry; the torque is sum_muscles F r(theta_e) / 1000 [N m] with signed moment arms.
//
// This is the one implementation of psi -> torque: the offline calibration and the on-arm
// estimator both step it once per 100 Hz sample from zero state. step() allocates nothing and
// throws nothing.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "axo/models/emg_chain.hpp"
#include "axo/models/hill_muscle.hpp"
#include "axo/models/muscle_geometry.hpp"

namespace axo::models {

inline constexpr std::size_t kMaxMuscles = 4;

struct MuscleSpec {
  Muscle muscle{};
  HillParameters hill{};
};

class MuscleTorqueModel {
 public:
  /// Throws std::invalid_argument for no muscles, more than 4, or parameters HillMuscle or
  /// ExcitationFilter refuse.
  MuscleTorqueModel(const std::vector<MuscleSpec>& muscles, MuscleGeometry geometry,
                    double sample_period_s = 0.01);
  /// psi[m] for muscle m (in construction order); angles in degrees. Returns the elbow torque.
  double step(const std::array<double, kMaxMuscles>& psi, double elbow_deg,
              double shoulder_deg) noexcept;
  std::size_t size() const noexcept { return n_; }
  /// The last step's activation and force of muscle m.
  double activation(std::size_t m) const noexcept { return last_a_[m]; }
  double force_N(std::size_t m) const noexcept { return last_F_[m]; }
  void reset() noexcept;

 private:
  std::size_t n_{0};
  MuscleGeometry geometry_;
  std::array<Muscle, kMaxMuscles> id_{};
  std::array<double, kMaxMuscles> A_{};
  std::array<std::optional<ExcitationFilter>, kMaxMuscles> excitation_;
  std::array<std::optional<HillMuscle>, kMaxMuscles> hill_;
  std::array<double, kMaxMuscles> last_a_{}, last_F_{};
};

}  // namespace axo::models
