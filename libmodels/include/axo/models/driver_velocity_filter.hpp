// The ESCON driver's "averaged speed" output: a first-order low-pass at 5 Hz applied inside the
// driver before the velocity is logged
// (`docs/reference/model.md#one-joint-motor-gear-and-friction`).
//
//   tau dy/dt = w - y,   tau = 1 / (2 pi f_c),  f_c = 5 Hz
//
// Two forms: the continuous right-hand side (integrated together with the motor), and the exact
// discrete update for an input that is linear between samples (first-order hold), used to filter an
// already simulated velocity sampled at irregular instants.
#pragma once

#include <cmath>
#include <numbers>

namespace axo::models {

inline constexpr double kDriverVelocityFilterCutoffHz = 5.0;

inline constexpr double driver_velocity_filter_time_constant_s(
    double cutoff_Hz = kDriverVelocityFilterCutoffHz) {
  return 1.0 / (2.0 * std::numbers::pi * cutoff_Hz);
}

/// dy/dt of the continuous filter.
template <class T>
T driver_velocity_filter_derivative(const T& y, const T& omega, double time_constant_s) {
  return (omega - y) / T(time_constant_s);
}

/// Exact step of the filter over h seconds when its input goes linearly from u0 to u1:
///   y1 = a y0 + (1 - a) u0 + (u1 - u0) (1 - tau (1 - a) / h),  a = exp(-h / tau).
template <class T>
T driver_velocity_filter_step_foh(const T& y0, const T& u0, const T& u1, double h_s,
                                  double time_constant_s) {
  const double a = std::exp(-h_s / time_constant_s);
  const double ramp_gain = 1.0 - time_constant_s * (1.0 - a) / h_s;
  return T(a) * y0 + T(1.0 - a) * u0 + (u1 - u0) * T(ramp_gain);
}

}  // namespace axo::models
