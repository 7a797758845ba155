#include "axo/ident/optim/box_least_squares.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace axo::ident {

namespace {

/// The problem's data: G (upper triangle read, symmetric), b, c, the bounds.
struct BoxProblem {
  std::size_t n;
  const double *G, *b;
  double c;
  const double *lower, *upper;
  double g(std::size_t i, std::size_t j) const { return i <= j ? G[i * n + j] : G[j * n + i]; }
  /// q(s) = s' G s - 2 b' s + c.
  double q(const std::array<double, kMaxBoxUnknowns>& s) const {
    double out = c;
    for (std::size_t i = 0; i < n; ++i) {
      double gs = 0;
      for (std::size_t j = 0; j < n; ++j) gs += g(i, j) * s[j];
      out += s[i] * gs - 2.0 * b[i] * s[i];
    }
    return out;
  }
};

void check_arguments(std::size_t n, const double* lower, const double* upper) {
  if (n == 0 || n > kMaxBoxUnknowns)
    throw std::invalid_argument("box_least_squares: n = " + std::to_string(n) + ", expected 1 to " +
                                std::to_string(kMaxBoxUnknowns));
  for (std::size_t i = 0; i < n; ++i)
    if (!(lower[i] <= upper[i]))
      throw std::invalid_argument("box_least_squares: lower bound " + std::to_string(i) +
                                  " is above its upper bound");
}

/// The free unknowns' minimiser with the others held at their bounds in `s`: the normal
/// equations G_FF s_F = b_F - G_FB s_B, by Cholesky. (Written out rather than Eigen's LLT, which
/// rounds differently: the default calibration's published figures are reproduced by this one;
/// measured, the bundled bench 4-muscle result moves from 1.014 x to 1.074 x the floor with
/// Eigen's.) False when G_FF is singular (relative to `scale`) or the minimiser leaves the box.
bool solve_free(const BoxProblem& p, const std::size_t* free, std::size_t k, double scale,
                std::array<double, kMaxBoxUnknowns>& s) {
  double A[kMaxBoxUnknowns][kMaxBoxUnknowns], r[kMaxBoxUnknowns];
  for (std::size_t u = 0; u < k; ++u) {
    r[u] = p.b[free[u]];
    for (std::size_t j = 0; j < p.n; ++j) r[u] -= p.g(free[u], j) * s[j];  // s_F is 0 here
    for (std::size_t v = 0; v < k; ++v) A[u][v] = p.g(free[u], free[v]);
  }
  for (std::size_t u = 0; u < k; ++u) {
    for (std::size_t v = 0; v < u; ++v) {
      for (std::size_t w = 0; w < v; ++w) A[u][v] -= A[u][w] * A[v][w];
      A[u][v] /= A[v][v];
    }
    double d = A[u][u];
    for (std::size_t w = 0; w < u; ++w) d -= A[u][w] * A[u][w];
    if (!(d > 1e-12 * scale)) return false;
    A[u][u] = std::sqrt(d);
  }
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
    if (!(r[u] >= p.lower[free[u]] && r[u] <= p.upper[free[u]])) inside = false;
    s[free[u]] = r[u];
  }
  return inside;
}

}  // namespace

BoxLeastSquaresResult box_least_squares(std::size_t n, const double* G, const double* b, double c,
                                        const double* lower, const double* upper) {
  check_arguments(n, lower, upper);
  const BoxProblem p{n, G, b, c, lower, upper};
  double scale = 0;  // for the singularity test
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(p.g(i, i)));
  BoxLeastSquaresResult best;
  best.q = std::numeric_limits<double>::infinity();
  std::size_t patterns = 1;
  for (std::size_t i = 0; i < n; ++i) patterns *= 3;
  for (std::size_t pattern = 0; pattern < patterns; ++pattern) {
    // Digit i of the pattern in base 3: 0 free, 1 at the lower bound, 2 at the upper bound.
    std::array<double, kMaxBoxUnknowns> s{};
    std::size_t free[kMaxBoxUnknowns], k = 0;
    for (std::size_t i = 0, code = pattern; i < n; ++i, code /= 3) {
      if (code % 3 == 0)
        free[k++] = i;
      else
        s[i] = code % 3 == 1 ? lower[i] : upper[i];
    }
    if (k > 0 && !solve_free(p, free, k, scale, s)) continue;
    const double q = p.q(s);
    if (q < best.q) {
      best.q = q;
      best.s = s;
    }
  }
  best.q = std::max(best.q, 0.0);
  return best;
}

}  // namespace axo::ident
