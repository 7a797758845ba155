// A templated fixed-step integrator of the two-joint arm for fitting (RK4 with sub-steps, current
// held by zero or first order, optional driver 5 Hz filter on each motor speed): the libmodels
// arm equations with Ceres' Jet types flowing through, so the refit gets exact derivatives.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "axo/ident/sim/input_hold.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/models/arm_dynamics.hpp"
#include "axo/models/driver_velocity_filter.hpp"

namespace axo::ident {

/// Writes the simulated motor-side velocities N theta' (filtered when sim.driver_filter) at each
/// sample into out[k][j]. The arm starts at rest-or-moving state (theta0, dtheta0); each filter
/// starts at its motor speed.
template <class T>
void simulate_arm_velocity(const models::ArmModel<T>& arm, const double* time_s,
                           const std::array<double, 2>* current_A, std::size_t n,
                           const std::array<double, 2>& theta0,
                           const std::array<double, 2>& dtheta0, const JointVelocitySimulation& sim,
                           std::array<T, 2>* out) {
  using V = models::Vec2<T>;
  if (n == 0) return;
  const double tau_f = models::driver_velocity_filter_time_constant_s();
  const double N0 = arm.joints[0].gear_ratio, N1 = arm.joints[1].gear_ratio;
  V q{T(theta0[0]), T(theta0[1])}, dq{T(dtheta0[0]), T(dtheta0[1])};
  V y{T(N0 * dtheta0[0]), T(N1 * dtheta0[1])};
  out[0] = {y(0), y(1)};
  auto f = [&](const V& qa, const V& dqa, const V& ya, const std::array<double, 2>& i, V& dq_out,
               V& ddq_out, V& dy_out) {
    dq_out = dqa;
    ddq_out = models::arm_acceleration(arm, qa, dqa, V(T(i[0]), T(i[1])));
    dy_out(0) = models::driver_velocity_filter_derivative(ya(0), T(N0) * dqa(0), tau_f);
    dy_out(1) = models::driver_velocity_filter_derivative(ya(1), T(N1) * dqa(1), tau_f);
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double t0 = time_s[k], t1 = time_s[k + 1];
    auto u = [&](double t) -> std::array<double, 2> {
      return {hold_value(sim.hold, t, t0, t1, current_A[k][0], current_A[k + 1][0]),
              hold_value(sim.hold, t, t0, t1, current_A[k][1], current_A[k + 1][1])};
    };
    if (sim.integrator == FitIntegrator::euler) {
      V a, b, c;
      f(q, dq, y, u(t0), a, b, c);
      const double h = t1 - t0;
      const V dq_next = dq + T(h) * b;
      for (int j = 0; j < 2; ++j)
        y(j) = models::driver_velocity_filter_step_foh(y(j), T(j ? N1 : N0) * dq(j),
                                                       T(j ? N1 : N0) * dq_next(j), h, tau_f);
      q = q + T(h) * a;
      dq = dq_next;
    } else {
      const int m = sim.substeps;
      const double h = (t1 - t0) / m;
      for (int s = 0; s < m; ++s) {
        const double ta = t0 + s * h;
        V k1q, k1v, k1y, k2q, k2v, k2y, k3q, k3v, k3y, k4q, k4v, k4y;
        const T hh(0.5 * h), hf(h);
        f(q, dq, y, u(ta), k1q, k1v, k1y);
        f(q + hh * k1q, dq + hh * k1v, y + hh * k1y, u(ta + 0.5 * h), k2q, k2v, k2y);
        f(q + hh * k2q, dq + hh * k2v, y + hh * k2y, u(ta + 0.5 * h), k3q, k3v, k3y);
        f(q + hf * k3q, dq + hf * k3v, y + hf * k3y, u(ta + h), k4q, k4v, k4y);
        const T w(h / 6.0);
        q = q + w * (k1q + T(2) * k2q + T(2) * k3q + k4q);
        dq = dq + w * (k1v + T(2) * k2v + T(2) * k3v + k4v);
        y = y + w * (k1y + T(2) * k2y + T(2) * k3y + k4y);
      }
    }
    if (sim.driver_filter)
      out[k + 1] = {y(0), y(1)};
    else
      out[k + 1] = {T(N0) * dq(0), T(N1) * dq(1)};
  }
}

}  // namespace axo::ident
