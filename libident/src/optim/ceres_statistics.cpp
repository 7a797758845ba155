#include "optim/ceres_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "axo/ident/base/residual_correlation.hpp"

namespace axo::ident {

void apply_bounds(ceres::Problem& problem, const std::vector<ScalarParameter>& parameters) {
  for (const auto& p : parameters) {
    problem.SetParameterLowerBound(p.value, 0, p.lower);
    problem.SetParameterUpperBound(p.value, 0, p.upper);
  }
}

namespace {

/// The covariance of the free blocks (dense SVD; a rank-deficient Jacobian fails and is reported
/// as not identifiable), scaled by `scale`: standard errors and strongly correlated pairs.
void covariance_errors(ceres::Problem& problem, const std::vector<const double*>& free_blocks,
                       double scale, FitStatistics& st) {
  ceres::Covariance::Options opt;
  opt.algorithm_type = ceres::DENSE_SVD;
  opt.null_space_rank = 0;  // a rank-deficient Jacobian fails: reported as not identifiable
  opt.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(opt);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t a = 0; a < free_blocks.size(); ++a)
    for (std::size_t b = a; b < free_blocks.size(); ++b)
      pairs.emplace_back(free_blocks[a], free_blocks[b]);
  if (!cov.Compute(pairs, &problem)) {
    for (auto& e : st.parameters)
      if (e.at_bound.empty()) e.identifiable = false;
    return;
  }
  // Rank check: the full covariance of the free blocks.
  const std::size_t nf = free_blocks.size();
  std::vector<double> full(nf * nf);
  cov.GetCovarianceMatrix(free_blocks, full.data());
  std::vector<std::string> free_names;
  for (const auto& e : st.parameters)
    if (e.at_bound.empty()) free_names.push_back(e.name);
  for (std::size_t a = 0; a < nf; ++a)
    for (std::size_t b = a + 1; b < nf; ++b) {
      const double d = std::sqrt(full[a * nf + a] * full[b * nf + b]);
      if (d > 0 && std::abs(full[a * nf + b] / d) > 0.99)
        st.strongly_correlated.emplace_back(free_names[a], free_names[b]);
    }
  for (std::size_t k = 0, fk = 0; k < st.parameters.size(); ++k) {
    if (!st.parameters[k].at_bound.empty()) continue;
    const double var = full[fk * nf + fk];
    if (var > 0 && std::isfinite(var))
      st.parameters[k].std_error = std::sqrt(var * scale);
    else
      st.parameters[k].identifiable = false;
    ++fk;
  }
}

}  // namespace

FitStatistics parameter_statistics(ceres::Problem& problem,
                                   const std::vector<ScalarParameter>& parameters,
                                   const std::vector<std::size_t>& record_sizes) {
  FitStatistics st;
  std::vector<double> r;
  double cost = 0.0;
  ceres::Problem::EvaluateOptions eval;
  problem.Evaluate(eval, &cost, &r, nullptr, nullptr);
  st.residuals = r.size();
  st.rss = std::inner_product(r.begin(), r.end(), r.begin(), 0.0);

  const ResidualCorrelation correlation = residual_correlation(r, record_sizes);
  st.lag1_autocorrelation = correlation.lag1_autocorrelation;
  st.variance_inflation = correlation.variance_inflation;

  std::vector<const double*> free_blocks;
  std::vector<double*> held;
  for (const auto& p : parameters) {
    ParameterEstimate e;
    e.name = p.name;
    e.value = *p.value;
    e.lower = p.lower;
    e.upper = p.upper;
    const double tol = 1e-6 * (p.upper - p.lower);
    if (*p.value - p.lower <= tol) e.at_bound = "lower";
    if (p.upper - *p.value <= tol) e.at_bound = "upper";
    if (!e.at_bound.empty()) {
      problem.SetParameterBlockConstant(p.value);
      held.push_back(p.value);
    } else
      free_blocks.push_back(p.value);
    st.parameters.push_back(e);
  }
  const double dof = static_cast<double>(st.residuals) - static_cast<double>(free_blocks.size());
  st.residual_std = dof > 0 ? std::sqrt(st.rss / dof) : 0.0;
  if (!free_blocks.empty() && dof > 0)
    covariance_errors(problem, free_blocks,
                      st.residual_std * st.residual_std * st.variance_inflation, st);
  for (double* b : held) problem.SetParameterBlockVariable(b);
  return st;
}

}  // namespace axo::ident
