// The Levenberg-Marquardt polish (Ceres) of a least-squares problem (problem.hpp) from a starting
// point (a global method's best), inside the bounds, and the standard errors, at-bound flags and
// strong correlations at a point (for the muscle calibration,
// muscle/muscle_optimizer_adaptor.hpp).
//
// Each parameter is its own scalar block. The Jacobian is by forward differences through the
// problem's residuals_and_differences (problem.hpp; the muscle problem moves only the parameter's
// own muscle), on `threads` threads. Steps are one_sided_difference_steps below: 1e-7 of each
// parameter's range, taken inward at an upper bound or where the forward point would break a
// constraint. Parameters the problem holds (the muscle delays, integers of grid samples) stay at
// the start's values. A trial point that breaks a constraint is refused as a failed step, so the
// result stays feasible.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/optim/optimizer.hpp"
#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

struct PolishSettings {
  int max_iterations{200};
  int threads{1};
  double function_tolerance{
      1e-7};  ///< relative cost change; the last 1e-4 of the MSE is not worth 4x the time
  /// Polled after every iteration: when set, the polish throws Interrupted (interrupt.hpp).
  const std::atomic<bool>* stop{nullptr};
  /// Optional: sees each finished iteration (1-based) and the fit MSE then.
  std::function<void(int iteration, double mse)> on_iteration;
};

struct PolishResult {
  std::vector<double> x;
  Evaluation best;
  long evaluations{};  ///< objective evaluations (one per point, perturbed points included)
  int iterations{};
  std::string termination;
  std::vector<double> history;  ///< fit MSE after each iteration
  /// Objective evaluations spent by the end of each iteration (counted: the trust region's line
  /// search on a bounded problem takes more than one Jacobian in some iterations)
  std::vector<long> history_evaluations;
};

/// The fraction of each parameter's range the polish steps by in its forward differences.
inline constexpr double kPolishStepFraction = 1e-7;

/// The polish's one-sided difference step of each parameter at a feasible x: `fraction` of its
/// range, forward, or backward where the forward point leaves the box or breaks a constraint; 0
/// (no column: the Jacobian's column is zero) for a held parameter and where neither direction is
/// feasible. The one rule the polish, the uncertainty and the benchmarks that time the polish's
/// Jacobian use. Throws std::invalid_argument when x is of the wrong size or fraction is not in
/// (0, 1).
std::vector<double> one_sided_difference_steps(const LeastSquaresProblem& problem,
                                               const std::vector<double>& x,
                                               double fraction = kPolishStepFraction);

/// The parameters one_sided_difference_steps moves (a non-zero step), in order, with their steps:
/// the `columns` and `steps` of LeastSquaresProblem::residuals_and_differences.
struct DifferenceColumns {
  std::vector<std::size_t> columns;
  std::vector<double> steps;
};
DifferenceColumns difference_columns(const LeastSquaresProblem& problem,
                                     const std::vector<double>& x,
                                     double fraction = kPolishStepFraction);

/// How well the data pin each parameter down at x (no solve), from the forward-difference
/// Jacobian J of the fit residuals with columns scaled by each parameter's search range:
/// H = Js^T Js, s^2 = RSS / (n - p) inflated by (1 + rho) / (1 - rho) for the residuals' lag-1
/// autocorrelation; marginal SE_j = s range_j sqrt((H^-1)_jj) (H inverted through its
/// eigen-decomposition, so a flat direction gives a huge SE instead of a failure), conditional
/// SE_j = s range_j / sqrt(H_jj) (the others held at their values). A parameter whose marginal SE
/// exceeds half its search range is `poorly identifiable`: the data do not place it inside the
/// bounds. Elimination is sequential (the worst is held at its value and the rest re-analysed),
/// so the others' errors are conditional on the poorly identifiable ones. Parameters on a bound and
/// the delays (integers of grid samples) are held and get none.
struct LeastSquaresUncertainty {
  std::vector<std::string> names;
  std::vector<std::optional<double>> marginal_se, conditional_se;
  std::vector<std::string> at_bound;  ///< "", "lower", "upper"
  std::vector<bool> identifiable;     ///< false when poorly identifiable (or held)
  /// marginal_se of a poorly identifiable parameter: its error when it was eliminated (absent
  /// when beyond 1e6 ranges, i.e. the data say nothing about it).
  std::vector<std::pair<std::string, std::string>> strongly_correlated;  ///< |r| > 0.99
  double residual_std{}, variance_inflation{1.0};
};
LeastSquaresUncertainty least_squares_uncertainty(const LeastSquaresProblem& problem,
                                                  const std::vector<double>& x, int threads = 1);

/// Throws std::invalid_argument when x0 is infeasible or of the wrong size; Interrupted
/// (interrupt.hpp) when settings.stop is set.
PolishResult polish_least_squares(const LeastSquaresProblem& problem, const std::vector<double>& x0,
                                  const PolishSettings& settings);

/// The polish as an algorithm of a method (methods.hpp): from the previous algorithm's best,
/// when it is feasible. The problem must be a LeastSquaresProblem.
class LevenbergMarquardt final : public Optimizer {
 public:
  /// Throws std::invalid_argument unless max_iterations >= 1 and screen_iterations >= 0. With
  /// screen_iterations > 0 and a run's candidates (a global method's best of each restart), each
  /// candidate is first polished for that many iterations (on the run's `screen` problem, a
  /// cheaper early objective, if given) and the full polish goes on from the best of them on the
  /// problem itself (a screen problem's best need not be its best). With `recombine` as well, the
  /// best recombination of the screened candidates block by block
  /// (LeastSquaresProblem::recombine_blocks), when it fits better than the best of them, is
  /// polished first and the best of them after it, and the better end is the result (a start
  /// that fits better need not polish to the better end): up to twice max_iterations.
  explicit LevenbergMarquardt(int max_iterations, int screen_iterations = 0,
                              bool recombine = false);
  std::string name() const override { return "lm"; }
  std::string description() const override { return "Ceres LM polish"; }
  std::string label() const override { return "LM polish"; }
  nlohmann::json settings() const override;
  /// Two polishes' iterations with the recombination (on_budget says so when one runs).
  double budget() const override { return recombine_ ? 2.0 * iterations_ : iterations_; }
  std::string budget_unit() const override { return "iterations"; }
  std::string describe_state(const nlohmann::json&) const override { return "its LM polish"; }
  OptimizerResult minimize(const Problem& problem, const OptimizerRun& run) const override;

 private:
  int iterations_, screen_;
  bool recombine_;
};

}  // namespace axo::ident
