#include "axo/models/emg_chain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace axo::models {

EmgEnvelope::EmgEnvelope(double fs)
    : high_(butterworth(kEmgFilterOrder, kEmgHighPassHz, fs, FilterBand::highpass)),
      low_(butterworth(kEmgFilterOrder, kEmgLowPassHz, fs, FilterBand::lowpass)) {}

ExcitationFilter::ExcitationFilter(double C1, double C2, double delay_s, double Ts) {
  if (!std::isfinite(C1) || !std::isfinite(C2))
    throw std::invalid_argument("ExcitationFilter: C1 and C2 must be finite");
  if (!(Ts > 0) || !std::isfinite(delay_s) || delay_s < 0)
    throw std::invalid_argument("ExcitationFilter: need a positive period and a delay >= 0");
  const double ds = std::round(delay_s / Ts);
  if (ds > static_cast<double>(kMaxDelaySamples))
    throw std::invalid_argument("ExcitationFilter: delay beyond 64 samples");
  d_ = static_cast<std::size_t>(ds);
  beta1_ = C1 + C2;
  beta2_ = C1 * C2;
  alpha_ = 1.0 + beta1_ + beta2_;
}

double ExcitationFilter::step(double psi) noexcept {
  // The ring holds the last d+1 inputs; psi[n - d] is the oldest (zero before the start).
  ring_[head_] = psi;
  const std::size_t size = d_ + 1;
  const double delayed = ring_[(head_ + 1) % size];
  head_ = (head_ + 1) % size;
  const double v = alpha_ * delayed - beta1_ * v1_ - beta2_ * v2_;
  v2_ = v1_;
  v1_ = v;
  return v;
}

void ExcitationFilter::reset() noexcept {
  ring_.fill(0.0);
  head_ = 0;
  v1_ = v2_ = 0.0;
}

bool excitation_poles_admissible(double C1, double C2) noexcept {
  if (std::abs(C1) > 1 || std::abs(C2) > 1) return false;
  if (C1 < 0 && C2 < 0) return true;
  return (C1 < 0) != (C2 < 0) && std::abs(C1) > std::abs(C2);
}

double muscle_activation(double v, double A) noexcept {
  double a;
  if (std::abs(A) < 1e-6) {
    a = v;
  } else {
    const double x = std::clamp(A * v, -700.0, 700.0);
    a = std::expm1(x) / std::expm1(A);
  }
  if (!(a > 0)) return 0.0;  // also maps NaN to 0
  return a < 1 ? a : 1.0;
}

}  // namespace axo::models
