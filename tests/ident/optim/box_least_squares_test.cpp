// The box-constrained least squares of a few unknowns (optim/box_least_squares.hpp) against
// independent paths: the normal equations' closed-form solution when it lies inside the box, the
// clamp of the 1-unknown minimiser, and, for random problems with active bounds, a projected
// gradient descent run to convergence (a different algorithm reaching the same convex minimum);
// invalid arguments refused with their name.
#include "axo/ident/optim/box_least_squares.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"

using namespace axo::ident;

namespace {

double q_of(std::size_t n, const double* G, const double* b, double c, const double* s) {
  double q = c;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) q += s[i] * G[i * n + j] * s[j];
  for (std::size_t i = 0; i < n; ++i) q -= 2 * b[i] * s[i];
  return q;
}

}  // namespace

TEST(BoxLeastSquares, InsideTheBoxItIsTheNormalEquationsSolution) {
  // A = [[1, 0], [1, 1], [0, 2]], y = A (2, -1) + (0.1, -0.1, 0.05): s = (A'A)^-1 A'y by hand.
  const double A[3][2] = {{1, 0}, {1, 1}, {0, 2}}, y[3] = {2.1, 0.9, -1.95};
  double G[4] = {}, b[2] = {}, c = 0;
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < 2; ++i) {
      b[i] += A[r][i] * y[r];
      for (int j = 0; j < 2; ++j) G[i * 2 + j] += A[r][i] * A[r][j];
    }
    c += y[r] * y[r];
  }
  // G = [[2, 1], [1, 5]], det 9: s = [[5, -1], [-1, 2]] b / 9.
  const double s0 = (5 * b[0] - b[1]) / 9, s1 = (-b[0] + 2 * b[1]) / 9;
  const double lo[2] = {-10, -10}, hi[2] = {10, 10};
  const BoxLeastSquaresResult r = box_least_squares(2, G, b, c, lo, hi);
  EXPECT_NEAR(r.s[0], s0, 1e-12);
  EXPECT_NEAR(r.s[1], s1, 1e-12);
  double res = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = A[k][0] * s0 + A[k][1] * s1 - y[k];
    res += e * e;
  }
  EXPECT_NEAR(r.q, res, 1e-12);
}

TEST(BoxLeastSquares, OneUnknownIsTheClampedMinimiser) {
  const double G = 4, b = 10, c = 30, lo = 0, hi = 2;  // free minimiser 2.5
  const BoxLeastSquaresResult r = box_least_squares(1, &G, &b, c, &lo, &hi);
  EXPECT_DOUBLE_EQ(r.s[0], 2.0);
  EXPECT_DOUBLE_EQ(r.q, 4 * 4 - 2 * 10 * 2 + 30);
}

TEST(BoxLeastSquares, WithActiveBoundsItMatchesProjectedGradientDescent) {
  RandomStream rng(7);
  int active_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + trial % kMaxBoxUnknowns;
    // G = A'A of a random 6 x n A (positive definite), b = A'y.
    double A[6][kMaxBoxUnknowns], y[6], G[16] = {}, b[4] = {}, c = 0;
    for (auto& row : A)
      for (double& v : row) v = rng.normal();
    for (double& v : y) v = 3 * rng.normal();
    for (int r = 0; r < 6; ++r) {
      for (std::size_t i = 0; i < n; ++i) {
        b[i] += A[r][i] * y[r];
        for (std::size_t j = 0; j < n; ++j) G[i * n + j] += A[r][i] * A[r][j];
      }
      c += y[r] * y[r];
    }
    double lo[4], hi[4];
    for (std::size_t i = 0; i < n; ++i) {
      lo[i] = rng.uniform(-1.0, 0.0);
      hi[i] = lo[i] + rng.uniform(0.1, 1.0);
    }
    const BoxLeastSquaresResult r = box_least_squares(n, G, b, c, lo, hi);
    // Projected gradient, to convergence; step 0.5 / trace G <= 1 / (2 lambda_max), below the
    // 1 / L of the gradient 2 G s - 2 b.
    double step = 0;
    for (std::size_t i = 0; i < n; ++i) step += G[i * n + i];
    step = 0.5 / step;
    double s[4];
    for (std::size_t i = 0; i < n; ++i) s[i] = 0.5 * (lo[i] + hi[i]);
    for (int it = 0; it < 200000; ++it)
      for (std::size_t i = 0; i < n; ++i) {
        double grad = -2 * b[i];
        for (std::size_t j = 0; j < n; ++j) grad += 2 * G[i * n + j] * s[j];
        s[i] = std::clamp(s[i] - step * grad, lo[i], hi[i]);
      }
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(r.s[i], s[i], 1e-6) << "trial " << trial << ", unknown " << i;
      EXPECT_GE(r.s[i], lo[i]);
      EXPECT_LE(r.s[i], hi[i]);
      active_seen += s[i] == lo[i] || s[i] == hi[i];
    }
    EXPECT_NEAR(r.q, std::max(0.0, q_of(n, G, b, c, s)), 1e-9 * (1 + c)) << "trial " << trial;
  }
  EXPECT_GT(active_seen, 50);  // the bounds were active often: the test exercised them
}

TEST(BoxLeastSquares, RefusesBadArguments) {
  const double G[1] = {1}, b[1] = {1}, lo[1] = {1}, hi[1] = {0};
  try {
    box_least_squares(1, G, b, 0, lo, hi);
    ADD_FAILURE() << "crossed bounds accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "box_least_squares: lower bound 0 is above its upper bound");
  }
  EXPECT_THROW(box_least_squares(0, G, b, 0, hi, hi), std::invalid_argument);
  EXPECT_THROW(box_least_squares(5, G, b, 0, hi, hi), std::invalid_argument);
}
