#include "axo/ident/muscle/fourier_resample.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace axo::ident {

std::vector<double> fourier_resample(const std::vector<double>& x, std::size_t num) {
  const std::size_t Nx = x.size();
  if (Nx == 0 || num == 0) throw std::invalid_argument("fourier_resample: empty input or output");
  using cd = std::complex<double>;
  const double two_pi = 2.0 * std::numbers::pi;
  // rfft: X_k, k = 0 .. Nx/2.
  const std::size_t nx_half = Nx / 2 + 1;
  std::vector<cd> X(nx_half);
  for (std::size_t k = 0; k < nx_half; ++k) {
    cd s = 0.0;
    for (std::size_t n = 0; n < Nx; ++n) {
      const double a = -two_pi * static_cast<double>((k * n) % Nx) / static_cast<double>(Nx);
      s += x[n] * cd(std::cos(a), std::sin(a));
    }
    X[k] = s;
  }
  // Y: num/2 + 1 bins; copy the positive frequencies (and Nyquist, if present).
  std::vector<cd> Y(num / 2 + 1, 0.0);
  const std::size_t N = std::min(num, Nx);
  const std::size_t nyq = N / 2 + 1;
  for (std::size_t k = 0; k < nyq && k < Y.size() && k < X.size(); ++k) Y[k] = X[k];
  if (N % 2 == 0) {
    if (num < Nx)
      Y[N / 2] *= 2.0;  // downsampling: join the Nyquist components
    else if (Nx < num)
      Y[N / 2] *= 0.5;  // upsampling: split it
  }
  // irfft of length num, then scale by num / Nx.
  std::vector<double> y(num);
  for (std::size_t n = 0; n < num; ++n) {
    double s = Y[0].real();
    for (std::size_t k = 1; k < Y.size(); ++k) {
      const bool nyquist_bin = num % 2 == 0 && k == num / 2;
      const double a = two_pi * static_cast<double>((k * n) % num) / static_cast<double>(num);
      const double term = Y[k].real() * std::cos(a) - Y[k].imag() * std::sin(a);
      s += nyquist_bin ? term : 2.0 * term;
    }
    y[n] = s / static_cast<double>(num) * (static_cast<double>(num) / static_cast<double>(Nx));
  }
  return y;
}

std::pair<std::vector<double>, std::vector<double>> thesis_mode_envelope(
    const std::vector<double>& t, const std::vector<double>& raw, double fs) {
  if (t.size() != raw.size() || t.empty())
    throw std::invalid_argument("thesis_mode_envelope: sizes");
  const std::size_t N = raw.size();
  const std::size_t num =
      static_cast<std::size_t>(std::llround(static_cast<double>(N) * 100.0 / fs));
  const std::vector<double> r = fourier_resample(raw, num);
  models::EmgEnvelope env(100.0);
  std::vector<double> times(num), psi(num);
  for (std::size_t j = 0; j < num; ++j) {
    times[j] = t.front() +
               static_cast<double>(j) * static_cast<double>(N) / (fs * static_cast<double>(num));
    psi[j] = env.step(r[j]);
  }
  return {times, psi};
}

}  // namespace axo::ident
