// Estimated parameters with honest uncertainty, from a solved Ceres problem.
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

#include <optional>
#include <string>
#include <vector>

namespace axo::ident {

struct ParameterEstimate {
  std::string name;
  double value{};
  double lower{}, upper{};
  std::optional<double> std_error;  ///< absent when at a bound or not identifiable
  /// Standard error of the mean of per-log refits, when computed: what differs between logs
  /// (measurement effects the model leaves out) rather than noise alone.
  std::optional<double> between_logs_std_error;
  std::string at_bound;     ///< "", "lower" or "upper"
  bool identifiable{true};  ///< false when the covariance is rank deficient
};

struct FitStatistics {
  std::vector<ParameterEstimate> parameters;
  std::size_t residuals{};
  double rss{};
  double residual_std{};           ///< sqrt(RSS / (n - p))
  double lag1_autocorrelation{};   ///< pooled within records
  double variance_inflation{1.0};  ///< (1 + rho) / (1 - rho), at least 1
  /// Pairs of free parameters whose estimates are correlated beyond +-0.99: only a combination
  /// of the two is determined by the data.
  std::vector<std::pair<std::string, std::string>> strongly_correlated;
};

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

/// Silences Ceres' own log lines (glog) on the terminal: rank deficiency and other solver
/// findings are reported by the tools themselves, in the pack and the summary.
void quiet_solver_logging();

/// Adds the bounds of each scalar to the problem (blocks must already be in it).
void apply_bounds(ceres::Problem& problem, const std::vector<ScalarParameter>& parameters);

}  // namespace axo::ident
