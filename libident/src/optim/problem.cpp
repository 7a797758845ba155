#include "axo/ident/optim/problem.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "axo/ident/run/worker_pool.hpp"

namespace axo::ident {

bool better(const Evaluation& a, const Evaluation& b) noexcept {
  const bool fa = a.violation <= 0, fb = b.violation <= 0;
  if (fa && fb) return a.objective < b.objective;
  if (fa != fb) return fa;
  return a.violation < b.violation;
}

void evaluate_batched(const BatchBlackBox& f, std::size_t batch, int threads,
                      const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out) {
  const std::size_t n = x.size(), batches = (n + batch - 1) / batch;
  parallel_tasks(batches, threads, [&](std::size_t b) {
    const double* ptr[64];
    std::vector<const double*> many(batch > 64 ? batch : 0);
    const double** p = batch > 64 ? many.data() : ptr;
    const std::size_t first = b * batch, count = std::min(batch, n - first);
    for (std::size_t k = 0; k < count; ++k) p[k] = x[first + k].data();
    f(p, count, &out[first]);
  });
}

void Problem::evaluate_population(const std::vector<std::vector<double>>& x,
                                  std::vector<Evaluation>& out, int threads) const {
  out.resize(x.size());
  evaluate_batched(batch_black_box(), batch_size(), threads, x, out);
}

PopulationEvaluator Problem::population_evaluator(int threads) const {
  return [this, threads](const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out) {
    evaluate_population(x, out, threads);
  };
}

void LeastSquaresProblem::residuals_population(const std::vector<const double*>& x,
                                               const std::vector<double*>& out, int threads) const {
  const std::size_t batch = batch_size(), n = x.size(), batches = (n + batch - 1) / batch;
  parallel_tasks(batches, threads, [&](std::size_t b) {
    const std::size_t first = b * batch, count = std::min(batch, n - first);
    residuals(&x[first], count, &out[first]);
  });
}

void LeastSquaresProblem::residuals_and_differences(const double* x,
                                                    const std::vector<std::size_t>& columns,
                                                    const std::vector<double>& steps, double* r,
                                                    const std::vector<double*>& J,
                                                    int threads) const {
  const std::size_t D = dimension(), N = residual_count(), K = columns.size();
  if (steps.size() != K || J.size() != K)
    throw std::invalid_argument("residuals_and_differences: one step and one column per parameter");
  std::vector<std::vector<double>> points(K + 1, std::vector<double>(x, x + D)), rp(K + 1);
  std::vector<const double*> xp;
  std::vector<double*> out;
  for (std::size_t k = 0; k <= K; ++k) {
    if (k > 0) {
      if (columns[k - 1] >= D)
        throw std::invalid_argument("residuals_and_differences: column " +
                                    std::to_string(columns[k - 1]) + " of " + std::to_string(D) +
                                    " parameters");
      points[k][columns[k - 1]] += steps[k - 1];
    }
    rp[k].resize(N);
    xp.push_back(points[k].data());
    out.push_back(rp[k].data());
  }
  residuals_population(xp, out, threads);
  std::copy(rp[0].begin(), rp[0].end(), r);
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t n = 0; n < N; ++n) J[k][n] = (rp[k + 1][n] - rp[0][n]) / steps[k];
}

double Problem::violation(const double* x) const {
  Evaluation e;
  evaluate(&x, 1, &e);
  return e.violation;
}

BatchBlackBox Problem::batch_black_box() const {
  return [this](const double* const* x, std::size_t count, Evaluation* out) {
    evaluate(x, count, out);
  };
}

}  // namespace axo::ident
