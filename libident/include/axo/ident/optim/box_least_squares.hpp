// The least squares of a few unknowns in a box, exactly: minimise
//   q(s) = s' G s - 2 b' s + c   subject to  lower <= s <= upper
// for a symmetric positive semi-definite G of at most kMaxBoxUnknowns unknowns, the normal
// equations of a linear least squares (G = A'A, b = A'y, c = y'y). The calibration uses it to
// project out the muscles' forces, on which the torque depends linearly
// (muscle_objective.hpp, evaluate_projected_population).
//
// The method enumerates the 3^n active sets (each unknown free, at its lower or at its upper
// bound): for each, the free unknowns solve their normal equations with the others at their
// bounds (Cholesky; a singular or indefinite block is skipped), and a solution inside the box is
// a feasible point. The minimum of q over the problem is one of these (q is convex and its
// minimiser has some active set whose free part is the minimiser given the rest), and the
// all-bounds sets are always feasible, so the result is the exact minimum up to rounding. For
// n = 4 that is 81 tiny solves, far below one evaluation of the model behind it.
#pragma once

#include <array>
#include <cstddef>

namespace axo::ident {

inline constexpr std::size_t kMaxBoxUnknowns = 4;

struct BoxLeastSquaresResult {
  std::array<double, kMaxBoxUnknowns> s{};
  double q{};  ///< q(s), clamped at 0 (rounding can make a perfect fit slightly negative)
};

/// G is row-major n x n (only the upper triangle is read). Throws std::invalid_argument for n of
/// 0 or above kMaxBoxUnknowns, or a lower bound above its upper bound.
BoxLeastSquaresResult box_least_squares(std::size_t n, const double* G, const double* b, double c,
                                        const double* lower, const double* upper);

}  // namespace axo::ident
