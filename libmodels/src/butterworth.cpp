#include "axo/models/butterworth.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace axo::models {

namespace {

using cd = std::complex<double>;

/// Coefficients of prod (x - r_i), highest power first (numpy.poly).
std::vector<cd> poly(const std::vector<cd>& roots) {
  std::vector<cd> c{1.0};
  for (const cd& r : roots) {
    std::vector<cd> n(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      n[k] += c[k];
      n[k + 1] -= r * c[k];
    }
    c = std::move(n);
  }
  return c;
}

}  // namespace

IirCoefficients butterworth(std::size_t order, double cutoff_Hz, double fs_Hz, FilterBand band) {
  if (order < 1 || order > kMaxIirOrder)
    throw std::invalid_argument("butterworth: order must be 1.." + std::to_string(kMaxIirOrder));
  if (!(fs_Hz > 0) || !(cutoff_Hz > 0) || !(cutoff_Hz < fs_Hz / 2))
    throw std::invalid_argument("butterworth: need 0 < cutoff_Hz < sample_rate_Hz / 2 (cutoff " +
                                std::to_string(cutoff_Hz) + " Hz, rate " + std::to_string(fs_Hz) +
                                " Hz)");
  const int N = static_cast<int>(order);
  // scipy: Wn = 2 fc / fs, design at fs = 2, warped = 2 fs tan(pi Wn / fs) = 4 tan(pi Wn / 2).
  const double Wn = 2.0 * cutoff_Hz / fs_Hz;
  const double fs = 2.0;
  const double warped = 2.0 * fs * std::tan(std::numbers::pi * Wn / fs);
  // buttap: p = -exp(1j pi m / (2N)), m = -N+1, -N+3, ..., N-1; k = 1.
  std::vector<cd> z, p;
  for (int m = -N + 1; m < N; m += 2)
    p.push_back(-std::exp(cd(0.0, std::numbers::pi * m / (2.0 * N))));
  double k = 1.0;
  if (band == FilterBand::lowpass) {
    for (cd& x : p) x *= warped;
    k *= std::pow(warped, N);
  } else {
    cd prod_neg_p = 1.0;
    for (const cd& x : p) prod_neg_p *= -x;
    k *= std::real(1.0 / prod_neg_p);
    for (cd& x : p) x = warped / x;
    z.assign(order, cd(0.0, 0.0));
  }
  // bilinear_zpk with fs = 2: fs2 = 4.
  const double fs2 = 2.0 * fs;
  cd num = 1.0, den = 1.0;
  for (const cd& x : z) num *= (fs2 - x);
  for (const cd& x : p) den *= (fs2 - x);
  std::vector<cd> zz, pz;
  for (const cd& x : z) zz.push_back((fs2 + x) / (fs2 - x));
  for (const cd& x : p) pz.push_back((fs2 + x) / (fs2 - x));
  while (zz.size() < pz.size()) zz.push_back(-1.0);
  k *= std::real(num / den);
  const std::vector<cd> b = poly(zz), a = poly(pz);
  IirCoefficients c;
  c.order = order;
  for (std::size_t i = 0; i <= order; ++i) {
    c.b[i] = k * b[i].real();
    c.a[i] = a[i].real();
  }
  return c;
}

}  // namespace axo::models
