// Estimated parameters with honest uncertainty: the values, standard errors and bound flags a
// fit reports: plain values, shared by the motor fits (src/optim/ceres_statistics.hpp computes
// them from a solved Ceres problem) and the least-squares polish (optim/least_squares_polish.hpp).
#pragma once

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

}  // namespace axo::ident
