// The fast objective's kernel (private to libident): the exercise as the kernel reads it, the
// sink it hands each window sample's torques to, and the kernel itself, the inner loop of the
// muscle calibration (src/muscle/muscle_objective_kernel.cpp). FastMuscleObjective
// (axo/ident/muscle/muscle_objective.hpp) is its only user.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/models/muscle_torque_model.hpp"

namespace axo::ident {

/// One exercise prepared for the kernel (parameter-free).
struct KernelExercise {
  std::size_t samples{};       ///< grid length (lead-in and window)
  std::size_t window_start{};  ///< first Kin-Com sample on the grid
  std::array<std::vector<double>, models::kMaxMuscles>
      psi_padded;                                              ///< kMaxDelaySamples zeros first
  std::array<std::vector<double>, models::kMaxMuscles> dl_mm;  ///< length change per sample
  std::array<std::vector<double>, models::kMaxMuscles> arm_m;  ///< moment arm / 1000 [m]
  std::vector<double> torque_Nm;                               ///< measured, window
  bool fit{true};
};

/// The kernel: the modelled torque of one exercise for `count` (1..kObjectiveLanes) candidates,
/// each `13 * muscles` doubles, all assumed valid (see FastMuscleObjective). sink(n, tau) receives
/// the torque of every window sample n (0-based in the window) with tau[lane]; a sink whose
/// per_muscle() is true receives instead each muscle's share, tau[m * kObjectiveLanes + lane]
/// (their sum is the torque).
struct LaneTorqueSink {
  virtual void operator()(std::size_t n, const double* tau) = 0;
  virtual bool per_muscle() const { return false; }
  virtual ~LaneTorqueSink() = default;
};
void run_kernel_exercise(const KernelExercise& e, std::size_t muscles, const double* const* x,
                         std::size_t count, double sample_period_s, LaneTorqueSink& sink);
/// The kernel for one muscle alone: sink(n, tau) receives that muscle's torque share, tau[lane]
/// (x[l] is still a whole candidate). A parameter of one muscle moves only its share, so a
/// Jacobian column needs no more.
void run_kernel_exercise_muscle(const KernelExercise& e, std::size_t muscle, const double* const* x,
                                std::size_t count, double sample_period_s, LaneTorqueSink& sink);

}  // namespace axo::ident
