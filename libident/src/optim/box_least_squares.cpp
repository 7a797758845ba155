#include "axo/ident/optim/box_least_squares.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace axo::ident {

BoxLeastSquaresResult box_least_squares(std::size_t n, const double* G, const double* b, double c,
                                        const double* lower, const double* upper) {
  if (n == 0 || n > kMaxBoxUnknowns)
    throw std::invalid_argument("box_least_squares: n = " + std::to_string(n) + ", expected 1 to " +
                                std::to_string(kMaxBoxUnknowns));
  for (std::size_t i = 0; i < n; ++i)
    if (!(lower[i] <= upper[i]))
      throw std::invalid_argument("box_least_squares: lower bound " + std::to_string(i) +
                                  " is above its upper bound");
  const auto g = [&](std::size_t i, std::size_t j) { return i <= j ? G[i * n + j] : G[j * n + i]; };
  double scale = 0;  // for the singularity test
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(g(i, i)));
  const auto q_of = [&](const std::array<double, kMaxBoxUnknowns>& s) {
    double q = c;
    for (std::size_t i = 0; i < n; ++i) {
      double gs = 0;
      for (std::size_t j = 0; j < n; ++j) gs += g(i, j) * s[j];
      q += s[i] * gs - 2.0 * b[i] * s[i];
    }
    return q;
  };
  BoxLeastSquaresResult best;
  best.q = std::numeric_limits<double>::infinity();
  std::size_t patterns = 1;
  for (std::size_t i = 0; i < n; ++i) patterns *= 3;
  for (std::size_t p = 0; p < patterns; ++p) {
    // Digit i of p in base 3: 0 free, 1 at the lower bound, 2 at the upper bound.
    std::array<double, kMaxBoxUnknowns> s{};
    std::size_t free[kMaxBoxUnknowns], k = 0;
    for (std::size_t i = 0, code = p; i < n; ++i, code /= 3) {
      if (code % 3 == 0)
        free[k++] = i;
      else
        s[i] = code % 3 == 1 ? lower[i] : upper[i];
    }
    if (k > 0) {
      // Normal equations of the free unknowns: G_FF s_F = b_F - G_FB s_B, by Cholesky. (Written
      // out rather than Eigen's LLT, which rounds differently: the default calibration's
      // published figures are reproduced by this one; measured, the bundled bench 4-muscle
      // result moves from 1.014 x to 1.074 x the floor with Eigen's.)
      double A[kMaxBoxUnknowns][kMaxBoxUnknowns], r[kMaxBoxUnknowns];
      for (std::size_t u = 0; u < k; ++u) {
        r[u] = b[free[u]];
        for (std::size_t j = 0; j < n; ++j) r[u] -= g(free[u], j) * s[j];  // s_F is 0 here
        for (std::size_t v = 0; v < k; ++v) A[u][v] = g(free[u], free[v]);
      }
      bool ok = true;
      for (std::size_t u = 0; u < k && ok; ++u) {
        for (std::size_t v = 0; v < u; ++v) {
          for (std::size_t w = 0; w < v; ++w) A[u][v] -= A[u][w] * A[v][w];
          A[u][v] /= A[v][v];
        }
        double d = A[u][u];
        for (std::size_t w = 0; w < u; ++w) d -= A[u][w] * A[u][w];
        if (!(d > 1e-12 * scale)) ok = false;
        A[u][u] = std::sqrt(d);
      }
      if (!ok) continue;
      for (std::size_t u = 0; u < k; ++u) {  // L y = r
        for (std::size_t w = 0; w < u; ++w) r[u] -= A[u][w] * r[w];
        r[u] /= A[u][u];
      }
      for (std::size_t u = k; u-- > 0;) {  // L' s = y
        for (std::size_t w = u + 1; w < k; ++w) r[u] -= A[w][u] * r[w];
        r[u] /= A[u][u];
      }
      bool inside = true;
      for (std::size_t u = 0; u < k; ++u) {
        if (!(r[u] >= lower[free[u]] && r[u] <= upper[free[u]])) inside = false;
        s[free[u]] = r[u];
      }
      if (!inside) continue;
    }
    const double q = q_of(s);
    if (q < best.q) {
      best.q = q;
      best.s = s;
    }
  }
  best.q = std::max(best.q, 0.0);
  return best;
}

}  // namespace axo::ident
