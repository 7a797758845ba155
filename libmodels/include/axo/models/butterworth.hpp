// Butterworth filter design and a causal IIR filter
// (`docs/reference/model.md#emg-to-muscle-activation`, steps 2 and 4).
//
// The design follows scipy.signal.butter for digital filters exactly: the analog prototype's
// poles, the cut-off pre-warped with tan, lp2lp / lp2hp, the bilinear transform, then the
// polynomial expansion; tests compare b and a with scipy 1.10's to 1e-12. No Debian package
// offers this design (iir1 is not in Debian 12), so it is written here, small and tested.
//
// IirFilter runs the difference equation in transposed direct form II (as scipy.signal.lfilter),
// from zero state, on fixed-size storage: step() allocates nothing and throws nothing.
#pragma once

#include <array>
#include <cstddef>

namespace axo::models {

enum class FilterBand { lowpass, highpass };

inline constexpr std::size_t kMaxIirOrder = 8;

struct IirCoefficients {
  std::size_t order{};
  std::array<double, kMaxIirOrder + 1> b{}, a{};  ///< a[0] = 1
};

/// Throws std::invalid_argument unless 1 <= order <= 8 and 0 < cutoff < fs / 2.
IirCoefficients butterworth(std::size_t order, double cutoff_Hz, double sample_rate_Hz,
                            FilterBand band);

class IirFilter {
 public:
  IirFilter() = default;
  explicit IirFilter(const IirCoefficients& c) : c_(c) {}
  double step(double x) noexcept {
    const std::size_t n = c_.order;
    const double y = c_.b[0] * x + z_[0];
    for (std::size_t k = 1; k < n; ++k) z_[k - 1] = c_.b[k] * x - c_.a[k] * y + z_[k];
    if (n > 0) z_[n - 1] = c_.b[n] * x - c_.a[n] * y;
    return y;
  }
  void reset() noexcept { z_.fill(0.0); }
  const IirCoefficients& coefficients() const noexcept { return c_; }

 private:
  IirCoefficients c_{};
  std::array<double, kMaxIirOrder> z_{};
};

}  // namespace axo::models
