// The EMG chain from raw Myo samples to muscle activation
// (`docs/reference/model.md#emg-to-muscle-activation`, thesis 9.2.1, 10.4.1).
//
//   raw int8 -> high-pass 4th-order Butterworth 30 Hz -> |.| -> low-pass 4th-order 6 Hz -> / 128
//   = psi  -> excitation filter with delay d (poles -C1, -C2, unit DC gain) = v
//   -> activation a = (exp(A v) - 1) / (exp(A) - 1), the limit a = v for |A| < 1e-6, clamped to [0,
//   1]
//
// EmgEnvelope runs at the stream's effective rate (the `causal` mode, the one the runtime runs);
// ExcitationFilter runs on the 100 Hz grid. Both start from zero state, allocate nothing per
// sample and throw nothing once constructed.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "axo/models/butterworth.hpp"

namespace axo::models {

inline constexpr double kEmgHighPassHz = 30.0;
inline constexpr double kEmgLowPassHz = 6.0;
inline constexpr std::size_t kEmgFilterOrder = 4;
inline constexpr double kEmgFullScale = 128.0;  ///< largest magnitude of a signed 8-bit sample

class EmgEnvelope {
 public:
  /// Designs both filters at `sample_rate_Hz`; throws std::invalid_argument when the rate cannot
  /// carry a 30 Hz high-pass (it must exceed 60 Hz).
  explicit EmgEnvelope(double sample_rate_Hz);
  /// One raw sample in, psi (the normalised linear envelope) out.
  double step(double raw) noexcept { return low_.step(std::abs(high_.step(raw))) / kEmgFullScale; }
  void reset() noexcept {
    high_.reset();
    low_.reset();
  }

 private:
  IirFilter high_, low_;
};

inline constexpr std::size_t kMaxDelaySamples = 64;

/// v[n] = alpha psi[n - d_s] - beta1 v[n-1] - beta2 v[n-2], beta1 = C1 + C2, beta2 = C1 C2,
/// alpha = 1 + beta1 + beta2; d_s = round(d / T_s) (half away from zero).
class ExcitationFilter {
 public:
  /// Throws std::invalid_argument for non-finite C1, C2, or a delay beyond 64 samples or negative.
  ExcitationFilter(double C1, double C2, double delay_s, double sample_period_s = 0.01);
  double step(double psi) noexcept;
  std::size_t delay_samples() const noexcept { return d_; }
  void reset() noexcept;

 private:
  double alpha_, beta1_, beta2_;
  std::size_t d_;
  std::array<double, kMaxDelaySamples + 1> ring_{};
  std::size_t head_{0};
  double v1_{0.0}, v2_{0.0};
};

/// True when C1, C2 satisfy thesis 9.2.1: |C1|, |C2| <= 1, and both negative, or of opposite signs
/// with |C1| > |C2|.
bool excitation_poles_admissible(double C1, double C2) noexcept;

/// a = (exp(A v) - 1) / (exp(A) - 1), a = v for |A| < 1e-6; clamped to [0, 1]; never NaN for
/// finite inputs (the exponent is bounded).
double muscle_activation(double v, double A) noexcept;

}  // namespace axo::models
