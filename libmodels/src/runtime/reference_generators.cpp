#include "axo/runtime/reference_generators.hpp"

#include <stdexcept>

namespace axo::runtime {

BangBangJerkTrajectory::BangBangJerkTrajectory(double theta_initial_rad, double theta_final_rad,
                                               double duration_s)
    : th0_(theta_initial_rad), th1_(theta_final_rad), T_(duration_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("BangBangJerkTrajectory: duration_s must be positive and finite");
  if (!std::isfinite(theta_initial_rad) || !std::isfinite(theta_final_rad))
    throw std::invalid_argument("BangBangJerkTrajectory: angles must be finite");
  jerk_ = 32.0 * (th1_ - th0_) / (T_ * T_ * T_);
}

ReferenceSample BangBangJerkTrajectory::at(double t) const noexcept {
  if (t <= 0) return {th0_, 0.0, 0.0};
  if (t >= T_) return {th1_, 0.0, 0.0};
  // Integrate the piecewise-constant jerk in closed form, segment by segment.
  const double bounds[4] = {0.0, T_ / 4, 3 * T_ / 4, T_};
  const double jerks[3] = {jerk_, -jerk_, jerk_};
  double a = 0, v = 0, p = th0_;
  for (int s = 0; s < 3; ++s) {
    const double t0 = bounds[s];
    const double h = (t < bounds[s + 1] ? t : bounds[s + 1]) - t0;
    const double j = jerks[s];
    p += v * h + a * h * h / 2 + j * h * h * h / 6;
    v += a * h + j * h * h / 2;
    a += j * h;
    if (t < bounds[s + 1]) break;
  }
  return {p, v, a};
}

Admittance::Admittance(double tick_s, double gain, double pole_rad_s) {
  if (!(tick_s > 0) || !(gain > 0) || !(pole_rad_s > 0) || !std::isfinite(tick_s) ||
      !std::isfinite(gain) || !std::isfinite(pole_rad_s))
    throw std::invalid_argument(
        "Admittance: tick_s, gain and pole_rad_s must be positive and finite");
  a_ = std::exp(-pole_rad_s * tick_s);
  b_ = gain / pole_rad_s * (1.0 - a_);
}

double Admittance::step(double tau) noexcept {
  v_ = a_ * v_ + b_ * tau;
  return v_;
}

}  // namespace axo::runtime
