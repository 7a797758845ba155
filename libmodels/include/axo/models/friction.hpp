// Motor friction (`docs/reference/model.md#one-joint-motor-gear-and-friction`, thesis 6.4-6.12).
//
// The thesis writes the friction as a current, i_f(w) = beta w + gamma sgm(w, sigma), scaled by a
// separate constant k_f into a torque on the motor side:
//
//   tau_f,m(w) = k_f i_f(w) = b w + tau_c sgm(w, sigma),   b = k_f beta,  tau_c = k_f gamma.
//
// w is always the MOTOR-side speed [rad/s]. Only (b, tau_c, sigma) enter the dynamics; (k_f, beta,
// gamma) are not separately identifiable
// (`docs/reference/model.md#one-joint-motor-gear-and-friction`, point 3).
#pragma once

#include "axo/models/sigmoid.hpp"

namespace axo::models {

/// Friction expressed as a current (the thesis's steady-state fit), motor side.
template <class T = double>
struct FrictionCurrent {
  T beta_A_s_per_rad{};  ///< viscous part [A/(rad/s)] (thesis: "b/k_t")
  T gamma_A{};           ///< Coulomb level [A] (thesis: "tau_c/k_t")
  T sigma_s_per_rad{};   ///< sigmoid steepness [s/rad]
};

/// Friction expressed as a torque on the motor side, the form the dynamics use.
template <class T = double>
struct MotorFriction {
  T viscous_Nm_s_per_rad{};  ///< b [N m/(rad/s)]
  T coulomb_Nm{};            ///< tau_c [N m]
  T sigma_s_per_rad{};       ///< sigmoid steepness [s/rad]
};

/// i_f(w) = beta w + gamma sgm(w, sigma) [A].
template <class T>
T friction_current_A(const FrictionCurrent<T>& f, const T& omega_motor_rad_s) {
  return f.beta_A_s_per_rad * omega_motor_rad_s +
         f.gamma_A * sgm(omega_motor_rad_s, f.sigma_s_per_rad);
}

/// tau_f,m(w) = b w + tau_c sgm(w, sigma) [N m], motor side.
template <class T>
T friction_torque_motor_side_Nm(const MotorFriction<T>& f, const T& omega_motor_rad_s) {
  return f.viscous_Nm_s_per_rad * omega_motor_rad_s +
         f.coulomb_Nm * sgm(omega_motor_rad_s, f.sigma_s_per_rad);
}

/// The torque form of a friction current scaled by k_f: b = k_f beta, tau_c = k_f gamma.
template <class T>
MotorFriction<T> scale_friction(const FrictionCurrent<T>& f, const T& k_f_Nm_per_A) {
  return {k_f_Nm_per_A * f.beta_A_s_per_rad, k_f_Nm_per_A * f.gamma_A, f.sigma_s_per_rad};
}

}  // namespace axo::models
