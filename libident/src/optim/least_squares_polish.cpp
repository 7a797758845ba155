#include "axo/ident/optim/least_squares_polish.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "axo/ident/base/residual_correlation.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "optim/ceres_statistics.hpp"

namespace axo::ident {

std::vector<double> one_sided_difference_steps(const LeastSquaresProblem& problem,
                                               const std::vector<double>& x, double fraction) {
  const std::size_t D = problem.dimension();
  if (x.size() != D)
    throw std::invalid_argument("one_sided_difference_steps: x has " + std::to_string(x.size()) +
                                " values, expected " + std::to_string(D));
  if (!(fraction > 0 && fraction < 1))
    throw std::invalid_argument("one_sided_difference_steps: fraction must be in (0, 1), got " +
                                std::to_string(fraction));
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  std::vector<double> steps(D, 0.0), moved = x;
  for (std::size_t j = 0; j < D; ++j) {
    if (problem.held(j)) continue;
    double h = fraction * (hi[j] - lo[j]);
    moved[j] = x[j] + h;
    if (moved[j] > hi[j] || problem.violation(moved.data()) > 0) {
      h = -h;
      moved[j] = x[j] + h;
    }
    if (!(moved[j] < lo[j]) && problem.violation(moved.data()) <= 0) steps[j] = h;
    moved[j] = x[j];
  }
  return steps;
}

DifferenceColumns difference_columns(const LeastSquaresProblem& problem,
                                     const std::vector<double>& x, double fraction) {
  const std::vector<double> h = one_sided_difference_steps(problem, x, fraction);
  DifferenceColumns c;
  for (std::size_t j = 0; j < h.size(); ++j)
    if (h[j] != 0) {
      c.columns.push_back(j);
      c.steps.push_back(h[j]);
    }
  return c;
}

namespace {

class Residuals final : public ceres::DynamicCostFunction {
 public:
  Residuals(const LeastSquaresProblem& obj, int threads, std::atomic<long>& evaluations)
      : obj_(obj), threads_(std::max(1, threads)), evaluations_(evaluations) {
    for (std::size_t j = 0; j < obj.dimension(); ++j) AddParameterBlock(1);
    SetNumResiduals(static_cast<int>(obj.residual_count()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::size_t D = obj_.dimension(), N = obj_.residual_count();
    std::vector<double> x(D);
    for (std::size_t j = 0; j < D; ++j) x[j] = parameters[j][0];
    if (obj_.violation(x.data()) > 0) return false;
    // One forward step per parameter whose Jacobian is wanted, where it stays feasible.
    std::vector<std::size_t> column;
    std::vector<double> step;
    if (jacobians) {
      const std::vector<double> h = one_sided_difference_steps(obj_, x);
      for (std::size_t j = 0; j < D; ++j) {
        if (!jacobians[j]) continue;
        if (h[j] == 0) {
          std::fill(jacobians[j], jacobians[j] + N, 0.0);
          continue;
        }
        column.push_back(j);
        step.push_back(h[j]);
      }
    }
    // x and each moved point count as an evaluation, however little of it the problem recomputes.
    evaluations_ += 1 + static_cast<long>(column.size());
    if (column.empty()) {
      obj_.residuals_population({x.data()}, {residuals}, threads_);
      return true;
    }
    std::vector<double*> J;
    for (std::size_t j : column) J.push_back(jacobians[j]);
    obj_.residuals_and_differences(x.data(), column, step, residuals, J, threads_);
    return true;
  }

 private:
  const LeastSquaresProblem& obj_;
  int threads_;
  std::atomic<long>& evaluations_;
};

class History final : public ceres::IterationCallback {
 public:
  History(std::vector<double>& h, std::vector<long>& spent, const std::atomic<long>& evaluations,
          double n, const PolishSettings& s)
      : h_(h), spent_(spent), evaluations_(evaluations), n_(n), s_(s) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    h_.push_back(2.0 * s.cost / n_);
    spent_.push_back(evaluations_.load());
    if (s_.on_iteration) s_.on_iteration(s.iteration, h_.back());
    return s_.stop && s_.stop->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  std::vector<double>& h_;
  std::vector<long>& spent_;
  const std::atomic<long>& evaluations_;
  double n_;
  const PolishSettings& s_;
};

}  // namespace

namespace {

/// The Ceres problem over x (in place), with bounds and the delays held constant.
struct PolishProblem {
  std::vector<double> lo, hi;
  std::vector<ScalarParameter> params;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<std::size_t> sizes;
};

PolishProblem build_problem(const LeastSquaresProblem& obj, std::vector<double>& x, int threads,
                            std::atomic<long>& evaluations) {
  const std::size_t D = obj.dimension();
  if (x.size() != D)
    throw std::invalid_argument("polish: x has " + std::to_string(x.size()) + " values, expected " +
                                std::to_string(D));
  PolishProblem pp;
  pp.lo = obj.lower();
  pp.hi = obj.upper();
  for (std::size_t j = 0; j < D; ++j) x[j] = std::clamp(x[j], pp.lo[j], pp.hi[j]);
  if (obj.violation(x.data()) > 0)
    throw std::invalid_argument("polish_muscle_fit: the starting point is infeasible");
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  pp.problem = std::make_unique<ceres::Problem>(po);
  std::vector<double*> blocks;
  for (std::size_t j = 0; j < D; ++j) blocks.push_back(&x[j]);
  pp.problem->AddResidualBlock(new Residuals(obj, threads, evaluations), nullptr, blocks);
  const std::vector<std::string> names = obj.parameter_names();
  for (std::size_t j = 0; j < D; ++j) {
    pp.params.push_back({names[j], &x[j], pp.lo[j], pp.hi[j]});
    pp.problem->SetParameterLowerBound(&x[j], 0, pp.lo[j]);
    pp.problem->SetParameterUpperBound(&x[j], 0, pp.hi[j]);
    if (obj.held(j)) pp.problem->SetParameterBlockConstant(&x[j]);
  }
  pp.sizes = obj.record_sizes();
  return pp;
}

}  // namespace

namespace {

/// H = Js' Js over the free parameters, the Jacobian's columns scaled by their search ranges.
Eigen::MatrixXd scaled_gram(const std::vector<std::vector<double>>& cols,
                            const std::vector<std::size_t>& free, const PolishProblem& pp,
                            std::size_t N) {
  const std::size_t p = free.size();
  Eigen::MatrixXd H(p, p);
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = a; b < p; ++b) {
      const std::size_t ja = free[a], jb = free[b];
      double h = 0;
      for (std::size_t n = 0; n < N; ++n) h += cols[ja][n] * cols[jb][n];
      h *= (pp.hi[ja] - pp.lo[ja]) * (pp.hi[jb] - pp.lo[jb]);
      H(a, b) = H(b, a) = h;
    }
  return H;
}

/// Sequential elimination: the parameter with the largest marginal error (relative to its
/// range) beyond half the range is poorly identifiable; it is held and the rest re-analysed, so a
/// flat direction (say L_max once the passive element is negligible) does not swamp the others.
/// `s` is the residual scale, inflated for autocorrelation.
void marginal_errors(const Eigen::MatrixXd& Hfull, const std::vector<std::size_t>& free,
                     const PolishProblem& pp, double s, LeastSquaresUncertainty& u) {
  const std::size_t p = free.size();
  std::vector<std::size_t> keep(p);
  for (std::size_t a = 0; a < p; ++a) keep[a] = a;
  while (!keep.empty()) {
    const std::size_t q = keep.size();
    Eigen::MatrixXd H(q, q);
    for (std::size_t a = 0; a < q; ++a)
      for (std::size_t b = 0; b < q; ++b) H(a, b) = Hfull(keep[a], keep[b]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
    const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(1e-300);
    const Eigen::MatrixXd& V = es.eigenvectors();
    const Eigen::MatrixXd C = V * lambda.cwiseInverse().asDiagonal() * V.transpose();
    std::size_t worst = 0;
    double worst_ratio = -1;
    for (std::size_t a = 0; a < q; ++a) {
      const double ratio = s * std::sqrt(std::max(0.0, C(a, a)));  // marginal SE / range
      if (!(ratio <= worst_ratio)) {
        worst_ratio = ratio;
        worst = a;
      }
    }
    if (!(worst_ratio > 0.5)) {  // all remaining are identifiable
      for (std::size_t a = 0; a < q; ++a) {
        const std::size_t j = free[keep[a]];
        u.marginal_se[j] = s * (pp.hi[j] - pp.lo[j]) * std::sqrt(std::max(0.0, C(a, a)));
        u.identifiable[j] = true;
      }
      for (std::size_t a = 0; a < q; ++a)
        for (std::size_t b = a + 1; b < q; ++b) {
          const double d = std::sqrt(C(a, a) * C(b, b));
          if (d > 0 && std::abs(C(a, b) / d) > 0.99)
            u.strongly_correlated.emplace_back(u.names[free[keep[a]]], u.names[free[keep[b]]]);
        }
      return;
    }
    const std::size_t j = free[keep[worst]];
    u.marginal_se[j] = std::isfinite(worst_ratio) && worst_ratio < 1e6
                           ? std::optional<double>(worst_ratio * (pp.hi[j] - pp.lo[j]))
                           : std::nullopt;
    keep.erase(keep.begin() + static_cast<std::ptrdiff_t>(worst));
  }
}

}  // namespace

LeastSquaresUncertainty least_squares_uncertainty(const LeastSquaresProblem& obj,
                                                  const std::vector<double>& x0, int threads) {
  std::vector<double> x = x0;
  std::atomic<long> evaluations{0};
  PolishProblem pp = build_problem(obj, x, threads, evaluations);
  const std::size_t D = obj.dimension(), N = obj.residual_count();
  LeastSquaresUncertainty u;
  u.names = obj.parameter_names();
  u.marginal_se.assign(D, std::nullopt);
  u.conditional_se.assign(D, std::nullopt);
  u.at_bound.assign(D, "");
  u.identifiable.assign(D, false);
  std::vector<std::size_t> free;
  for (std::size_t j = 0; j < D; ++j) {
    const double tol = 1e-6 * (pp.hi[j] - pp.lo[j]);
    if (x[j] - pp.lo[j] <= tol) u.at_bound[j] = "lower";
    if (pp.hi[j] - x[j] <= tol) u.at_bound[j] = "upper";
    if (!obj.held(j) && u.at_bound[j].empty()) free.push_back(j);
  }
  // Residuals and the Jacobian columns of the free parameters.
  Residuals cost(obj, threads, evaluations);
  std::vector<const double*> params(D);
  for (std::size_t j = 0; j < D; ++j) params[j] = &x[j];
  std::vector<double> r(N);
  std::vector<std::vector<double>> cols(D);
  std::vector<double*> jac(D, nullptr);
  for (std::size_t j : free) {
    cols[j].resize(N);
    jac[j] = cols[j].data();
  }
  if (!cost.Evaluate(params.data(), r.data(), jac.data()))
    throw std::invalid_argument("uncertainty: x is infeasible");
  const ResidualCorrelation correlation = residual_correlation(r, pp.sizes);
  u.variance_inflation = correlation.variance_inflation;
  const std::size_t p = free.size();
  u.residual_std = N > p ? std::sqrt(correlation.sum_of_squares / static_cast<double>(N - p)) : 0.0;
  if (p == 0) return u;
  const double s = u.residual_std * std::sqrt(u.variance_inflation);
  const Eigen::MatrixXd Hfull = scaled_gram(cols, free, pp, N);
  for (std::size_t a = 0; a < p; ++a)
    if (Hfull(a, a) > 0)
      u.conditional_se[free[a]] = s * (pp.hi[free[a]] - pp.lo[free[a]]) / std::sqrt(Hfull(a, a));
  marginal_errors(Hfull, free, pp, s, u);
  return u;
}

PolishResult polish_least_squares(const LeastSquaresProblem& obj, const std::vector<double>& x0,
                                  const PolishSettings& s) {
  if (s.max_iterations < 1)
    throw std::invalid_argument("polish: max_iterations must be at least 1");
  PolishResult out;
  out.x = x0;
  std::atomic<long> evaluations{0};
  PolishProblem pp = build_problem(obj, out.x, s.threads, evaluations);
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = s.max_iterations;
  opt.function_tolerance = s.function_tolerance;
  opt.gradient_tolerance = 1e-14;
  opt.parameter_tolerance = 1e-12;
  opt.num_threads = 1;  // the cost function threads itself
  opt.logging_type = ceres::SILENT;
  History history(out.history, out.history_evaluations, evaluations,
                  static_cast<double>(obj.residual_count()), s);
  opt.callbacks.push_back(&history);
  ceres::Solver::Summary summary;
  ceres::Solve(opt, pp.problem.get(), &summary);
  if (s.stop && s.stop->load()) throw Interrupted();
  out.iterations = static_cast<int>(summary.iterations.size());
  out.termination = summary.message;
  const double* xp = out.x.data();
  obj.evaluate(&xp, 1, &out.best);
  out.evaluations = evaluations.load();
  return out;
}

LevenbergMarquardt::LevenbergMarquardt(int max_iterations, int screen_iterations, bool recombine)
    : iterations_(max_iterations), screen_(screen_iterations), recombine_(recombine) {
  if (max_iterations < 1)
    throw std::invalid_argument("LevenbergMarquardt: max_iterations must be at least 1, got " +
                                std::to_string(max_iterations));
  if (screen_iterations < 0)
    throw std::invalid_argument("LevenbergMarquardt: screen_iterations must be at least 0, got " +
                                std::to_string(screen_iterations));
}

nlohmann::json LevenbergMarquardt::settings() const {
  nlohmann::json out = {{"polish_iterations", iterations_}};
  if (screen_ > 0) out["polish_screen_iterations"] = screen_;
  if (recombine_) out["polish_recombination"] = "blocks";
  return out;
}

namespace {

/// The start and every other candidate polished a few iterations each (on the screen problem),
/// judged on the whole problem; `from` becomes the best. With `recombine`, the best recombination
/// of the screened points block by block, when better than that best, goes to `combined`.
/// Returns the evaluations spent.
long screen_candidates(const LeastSquaresProblem& ls, const LeastSquaresProblem& sp,
                       const std::vector<std::vector<double>>& tries, const PolishSettings& ps,
                       int screen_iterations, bool recombine, int threads,
                       std::vector<double>& from, std::vector<double>& combined) {
  long screening = 0;
  PolishSettings q = ps;
  q.max_iterations = screen_iterations;
  q.on_iteration = nullptr;
  Evaluation best{INFINITY, INFINITY};
  std::vector<std::vector<double>> screened;
  for (const auto& t : tries) {
    const PolishResult s = polish_least_squares(sp, t, q);
    screening += s.evaluations;
    screened.push_back(s.x);
    // Judged on the problem the polish goes on with: a cheaper screen problem's best need not be
    // the whole one's.
    Evaluation whole = s.best;
    if (&sp != &ls) {
      const double* x = s.x.data();
      ls.evaluate(&x, 1, &whole);
      ++screening;
    }
    if (better(whole, best)) {
      best = whole;
      from = s.x;
    }
  }
  Evaluation e;
  if (recombine && ls.recombine_blocks(screened, threads, combined, e)) {
    screening += static_cast<long>(screened.size()) + 1;
    if (!better(e, best)) combined.clear();
  }
  return screening;
}

/// The recombination polished first, then the best candidate itself; the better end kept, the
/// second polish's progress going on from the first's.
PolishResult polish_both(const LeastSquaresProblem& ls, const std::vector<double>& combined,
                         const std::vector<double>& from, const PolishSettings& ps) {
  PolishResult pr = polish_least_squares(ls, combined, ps);
  PolishSettings second = ps;
  const int first_iterations = pr.iterations;
  const double first_best = pr.best.objective;
  second.on_iteration = [&](int iteration, double mse) {
    if (ps.on_iteration) ps.on_iteration(first_iterations + iteration, std::min(mse, first_best));
  };
  PolishResult other = polish_least_squares(ls, from, second);
  const long spent = pr.evaluations;
  for (std::size_t k = 0; k < other.history.size(); ++k) {
    pr.history.push_back(std::min(other.history[k], first_best));
    pr.history_evaluations.push_back(spent + other.history_evaluations[k]);
  }
  pr.evaluations += other.evaluations;
  if (better(other.best, pr.best)) {
    pr.x = std::move(other.x);
    pr.best = other.best;
  }
  return pr;
}

}  // namespace

OptimizerResult LevenbergMarquardt::minimize(const Problem& problem,
                                             const OptimizerRun& run) const {
  const auto* ls = dynamic_cast<const LeastSquaresProblem*>(&problem);
  if (!ls) throw std::invalid_argument("LevenbergMarquardt: the problem has no residuals");
  if (!run.start) throw std::invalid_argument("LevenbergMarquardt: needs a starting point");
  PolishSettings ps;
  ps.max_iterations = iterations_;
  ps.threads = run.threads;
  ps.stop = run.stop;
  ps.on_iteration = [&](int iteration, double mse) {
    if (run.on_progress) run.on_progress(iteration, Evaluation{mse, 0.0}, "");
  };
  OptimizerResult out;
  std::vector<double> from = *run.start;
  // A recombination of the screened candidates, when it is better than the best of them: it is
  // polished first, then the best candidate itself, and the better result is kept (a start that
  // fits better need not polish to the better end).
  std::vector<double> combined;
  long screening = 0;
  PolishResult pr;
  try {
    if (screen_ > 0 && run.candidates && !run.candidates->empty()) {
      const auto* sp = run.screen ? dynamic_cast<const LeastSquaresProblem*>(run.screen) : ls;
      if (!sp)
        throw std::invalid_argument("LevenbergMarquardt: the screen problem has no residuals");
      std::vector<std::vector<double>> tries{*run.start};
      for (const auto& c : *run.candidates)
        if (c != *run.start) tries.push_back(c);
      if (tries.size() > 1)
        screening = screen_candidates(*ls, *sp, tries, ps, screen_, recombine_, run.threads, from,
                                      combined);
    }
    if (combined.empty()) {
      // One polish where budget() counted two.
      if (recombine_ && run.on_budget) run.on_budget(iterations_);
      pr = polish_least_squares(*ls, from, ps);
    } else {
      pr = polish_both(*ls, combined, from, ps);
    }
  } catch (const Interrupted&) {
    out.interrupted = true;  // no state: a rerun polishes again from the same start
    return out;
  }
  out.x = pr.x;
  out.best = pr.best;
  out.evaluations = pr.evaluations + screening;
  out.convergence = pr.history;
  // The evaluations counted at each iteration, after the screening's.
  for (long spent : pr.history_evaluations)
    out.convergence_evaluations.push_back(static_cast<double>(screening + spent));
  return out;
}

}  // namespace axo::ident
