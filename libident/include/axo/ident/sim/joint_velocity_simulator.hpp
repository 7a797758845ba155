// A templated fixed-step integrator of the single-joint model for fitting: the same libmodels
// equations as simulate_joint, but written so that Ceres' Jet types flow through it and the fit
// gets exact derivatives by automatic differentiation (no finite differences).
//
// Classical Runge-Kutta 4 with `substeps` steps per sample interval (or the thesis's forward Euler
// with one step), the current held between samples by zero or first order, optionally followed by
// the driver's 5 Hz filter integrated as a second state. Its accuracy against CVODES is a test.
#pragma once

#include <cstddef>
#include <vector>

#include "axo/ident/sim/input_hold.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

enum class FitIntegrator { rk4, euler };

struct JointVelocitySimulation {
  InputHold hold{InputHold::first_order};
  FitIntegrator integrator{FitIntegrator::rk4};
  int substeps{4};            ///< RK4 steps per sample interval
  bool driver_filter{false};  ///< output the velocity after the driver's 5 Hz filter
};

/// Writes the simulated motor-side velocity at each of the n sample instants into out[0..n).
/// Both the motor and the filter start at omega0. The current may be a fitted quantity (type T,
/// e.g. rebuilt from the monitor with a fitted time constant) or data (double).
template <class T, class C = double>
void simulate_joint_velocity(const models::JointMotor<T>& p, const double* time_s,
                             const C* current_A, std::size_t n, const T& omega0,
                             const JointVelocitySimulation& sim, T* out) {
  if (n == 0) return;
  const double tau_f = models::driver_velocity_filter_time_constant_s();
  T w = omega0, y = omega0;
  out[0] = omega0;
  auto f = [&](const T& wv, const T& yv, const C& i, T& dw, T& dy) {
    dw = models::joint_acceleration_motor_side(p, T(i), wv);
    dy = models::driver_velocity_filter_derivative(yv, wv, tau_f);
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double t0 = time_s[k], t1 = time_s[k + 1];
    const C i0 = current_A[k], i1 = current_A[k + 1];
    if (sim.integrator == FitIntegrator::euler) {
      T dw, dy;
      f(w, y, i0, dw, dy);
      const double h = t1 - t0;
      const T w_next = w + T(h) * dw;
      y = models::driver_velocity_filter_step_foh(y, w, w_next, h, tau_f);
      w = w_next;
    } else {
      const int m = sim.substeps;
      const double h = (t1 - t0) / m;
      for (int s = 0; s < m; ++s) {
        const double ta = t0 + s * h;
        const C ia = hold_value(sim.hold, ta, t0, t1, i0, i1);
        const C im = hold_value(sim.hold, ta + 0.5 * h, t0, t1, i0, i1);
        const C ib = hold_value(sim.hold, ta + h, t0, t1, i0, i1);
        T k1w, k1y, k2w, k2y, k3w, k3y, k4w, k4y;
        f(w, y, ia, k1w, k1y);
        f(w + T(0.5 * h) * k1w, y + T(0.5 * h) * k1y, im, k2w, k2y);
        f(w + T(0.5 * h) * k2w, y + T(0.5 * h) * k2y, im, k3w, k3y);
        f(w + T(h) * k3w, y + T(h) * k3y, ib, k4w, k4y);
        w = w + T(h / 6.0) * (k1w + T(2) * k2w + T(2) * k3w + k4w);
        y = y + T(h / 6.0) * (k1y + T(2) * k2y + T(2) * k3y + k4y);
      }
    }
    out[k + 1] = sim.driver_filter ? y : w;
  }
}

}  // namespace axo::ident
