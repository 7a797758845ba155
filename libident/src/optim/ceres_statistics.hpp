// Standard errors from a solved Ceres problem (private to libident: Ceres stays out of its
// headers).
//
// Every fitted scalar is its own parameter block with bounds. After the solve:
// - a parameter within 1e-6 (relative to its range) of a bound is flagged `at_bound` and gets no
//   standard error (an error bar there would be misleading); it is held fixed while the others'
//   covariance is computed;
// - the covariance (ceres::Covariance, dense SVD) is scaled by the residual variance
//   s^2 = RSS / (n - p), and inflated by (1 + rho) / (1 - rho) where rho is the lag-1
//   autocorrelation of the residuals within records: simulation-error residuals are strongly
//   correlated in time, and treating them as independent would understate the error severalfold.
#pragma once

#include <ceres/ceres.h>

#include <string>
#include <vector>

#include "axo/ident/base/parameter_estimate.hpp"

namespace axo::ident {

struct ScalarParameter {
  std::string name;
  double* value;
  double lower, upper;
};

/// `record_sizes` splits the residual vector into records (autocorrelation is not taken across
/// record boundaries). Blocks held fixed for the covariance are released again afterwards.
FitStatistics parameter_statistics(ceres::Problem& problem,
                                   const std::vector<ScalarParameter>& parameters,
                                   const std::vector<std::size_t>& record_sizes);

/// Adds the bounds of each scalar to the problem (blocks must already be in it).
void apply_bounds(ceres::Problem& problem, const std::vector<ScalarParameter>& parameters);

}  // namespace axo::ident
