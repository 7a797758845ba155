#include "axo/ident/muscle/fourier_resample.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace axo::ident {
namespace {

using cd = std::complex<double>;

/// The largest prime factor of n (n >= 1).
std::size_t largest_prime_factor(std::size_t n) {
  std::size_t largest = 1;
  for (std::size_t p = 2; p * p <= n; ++p)
    while (n % p == 0) {
      largest = p;
      n /= p;
    }
  return n > 1 ? n : largest;
}

/// Eigen's FFT (kissfft), unscaled both ways.
void eigen_dft(std::vector<cd>& data, bool inverse) {
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<cd> out(data.size());
  const auto n = static_cast<Eigen::Index>(data.size());
  if (inverse)
    fft.inv(out.data(), data.data(), n);
  else
    fft.fwd(out.data(), data.data(), n);
  data.swap(out);
}

/// kissfft factors n into 2, 3, 4, 5 and then any prime by a direct butterfly, O(n p) for a prime
/// factor p; a length with a large prime factor goes through Bluestein's chirp-z instead: the same
/// DFT as a convolution, computed with power-of-two FFTs (O(n log n) for every n).
constexpr std::size_t kLargestDirectFactor = 64;

/// Unscaled DFT of any length: sum_j x_j exp(-+ 2 pi i j k / n).
void dft(std::vector<cd>& x, bool inverse) {
  const std::size_t n = x.size();
  if (n <= 1) return;
  if (largest_prime_factor(n) <= kLargestDirectFactor) return eigen_dft(x, inverse);
  // exp(-+ i pi k^2 / n) with k^2 taken modulo 2n, so the angle stays accurate for large k.
  const double sign = inverse ? 1.0 : -1.0;
  std::vector<cd> chirp(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto k2 = static_cast<double>((static_cast<unsigned long long>(k) * k) % (2 * n));
    chirp[k] = std::polar(1.0, sign * std::numbers::pi * k2 / static_cast<double>(n));
  }
  std::size_t m = 1;
  while (m < 2 * n - 1) m *= 2;
  std::vector<cd> a(m, 0.0), b(m, 0.0);
  for (std::size_t k = 0; k < n; ++k) a[k] = x[k] * chirp[k];
  b[0] = std::conj(chirp[0]);
  for (std::size_t k = 1; k < n; ++k) b[k] = b[m - k] = std::conj(chirp[k]);
  eigen_dft(a, false);
  eigen_dft(b, false);
  for (std::size_t k = 0; k < m; ++k) a[k] *= b[k];
  eigen_dft(a, true);
  const double scale = 1.0 / static_cast<double>(m);
  for (std::size_t k = 0; k < n; ++k) x[k] = a[k] * scale * chirp[k];
}

}  // namespace

std::vector<double> fourier_resample(const std::vector<double>& x, std::size_t num) {
  const std::size_t Nx = x.size();
  if (Nx == 0 || num == 0) throw std::invalid_argument("fourier_resample: empty input or output");
  // rfft: X_k, k = 0 .. Nx/2 (of the full transform, the rest is their conjugates).
  std::vector<cd> X(x.begin(), x.end());
  dft(X, false);
  X.resize(Nx / 2 + 1);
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
  // irfft of length num (the imaginary parts of the DC and Nyquist bins dropped, as numpy does):
  // the Hermitian spectrum, an inverse complex DFT, its real part; then scaled by num / Nx.
  std::vector<cd> full(num, 0.0);
  full[0] = Y[0].real();
  for (std::size_t k = 1; k < Y.size(); ++k) {
    const bool nyquist_bin = num % 2 == 0 && k == num / 2;
    if (nyquist_bin) {
      full[k] = Y[k].real();
    } else {
      full[k] = Y[k];
      full[num - k] = std::conj(Y[k]);
    }
  }
  dft(full, true);
  std::vector<double> y(num);
  for (std::size_t n = 0; n < num; ++n) y[n] = full[n].real() / static_cast<double>(Nx);
  return y;
}
std::vector<double> fourier_resample_direct(const std::vector<double>& x, std::size_t num) {
  if (x.empty() || num == 0)
    throw std::invalid_argument("fourier_resample_direct: empty input or output");
  const std::size_t nx = x.size();
  const double two_pi = 2.0 * std::numbers::pi;
  std::vector<cd> X(nx / 2 + 1);
  for (std::size_t k = 0; k < X.size(); ++k)
    for (std::size_t n = 0; n < nx; ++n)
      X[k] += x[n] * std::polar(1.0, -two_pi * static_cast<double>((k * n) % nx) / nx);
  std::vector<cd> Y(num / 2 + 1, 0.0);
  const std::size_t N = std::min(num, nx);
  for (std::size_t k = 0; k < N / 2 + 1 && k < Y.size(); ++k) Y[k] = X[k];
  if (N % 2 == 0 && num != nx) Y[N / 2] *= num < nx ? 2.0 : 0.5;
  std::vector<double> y(num);
  for (std::size_t n = 0; n < num; ++n) {
    double s = Y[0].real();
    for (std::size_t k = 1; k < Y.size(); ++k) {
      const double a = two_pi * static_cast<double>((k * n) % num) / num;
      const double term = Y[k].real() * std::cos(a) - Y[k].imag() * std::sin(a);
      s += (num % 2 == 0 && k == num / 2) ? term : 2.0 * term;
    }
    y[n] = s / static_cast<double>(nx);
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
