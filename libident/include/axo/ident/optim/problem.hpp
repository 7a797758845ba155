// The optimization problem, apart from the algorithms that solve it (as pagmo separates a problem
// from its algorithms): a box of bounds, an objective with a total constraint violation evaluated
// a batch of points at a time, and, for local least-squares methods, the residuals behind the
// objective.
//
// Constraints (g_i(x) <= 0) are reported as one total violation, sum max(0, g_i); every algorithm
// compares points by Deb's feasibility rules (`better`): a feasible point beats an infeasible one,
// two feasible points compare by objective, two infeasible ones by violation. No penalty weight to
// tune.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace axo::ident {

struct Evaluation {
  double objective{};
  double violation{};  ///< sum of max(0, g_i(x)); 0 when feasible
};

/// Deb's rules: true when a is better than b.
bool better(const Evaluation& a, const Evaluation& b) noexcept;

using BlackBox = std::function<Evaluation(const std::vector<double>& x)>;
/// Evaluates `count` points at once (x[k] has the problem's dimension), writing out[k]; must be
/// pure and thread-safe, and give each point the same result whatever batch it is in.
using BatchBlackBox =
    std::function<void(const double* const* x, std::size_t count, Evaluation* out)>;

/// Evaluates x[k] into out[k], `batch` points per call of f, the batches shared by `threads`
/// workers of the persistent pool (run/worker_pool.hpp; out must have x's size).
void evaluate_batched(const BatchBlackBox& f, std::size_t batch, int threads,
                      const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out);

/// A whole population at once: x[k] into out[k] (out has x's size), the work spread over threads
/// as the evaluator sees fit; the results must not depend on how (the population methods' one
/// parallel loop).
using PopulationEvaluator =
    std::function<void(const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out)>;

/// A bounded, constrained minimisation problem.
class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::size_t dimension() const = 0;
  virtual std::vector<double> lower() const = 0;
  virtual std::vector<double> upper() const = 0;
  /// Objective and violation of `count` points (1..batch_size()); pure, thread-safe, and the same
  /// for a point whatever batch it is in.
  virtual void evaluate(const double* const* x, std::size_t count, Evaluation* out) const = 0;
  /// How many points evaluate() handles best at once (its SIMD lanes).
  virtual std::size_t batch_size() const { return 1; }
  /// The violation alone (0 when feasible and the model is defined there), for methods that take
  /// the constraints apart from the objective. By default one evaluate().
  virtual double violation(const double* x) const;
  /// evaluate() as a BatchBlackBox.
  BatchBlackBox batch_black_box() const;
  /// Every point of x into out on `threads` workers. By default batches of batch_size(), one task
  /// each; a problem whose evaluation falls into independent parts (records) may override it to
  /// spread even one batch over the threads. Results as evaluate()'s, bit for bit, for any
  /// thread count.
  virtual void evaluate_population(const std::vector<std::vector<double>>& x,
                                   std::vector<Evaluation>& out, int threads) const;
  /// evaluate_population() on `threads` workers as a PopulationEvaluator.
  PopulationEvaluator population_evaluator(int threads) const;
  /// A problem that chooses some coordinates itself (variable projection: its objective at x is
  /// the best over them) writes the ones it chose for x into x, so that x then stands for the
  /// point that was scored. By default nothing to do.
  virtual void complete(std::vector<double>& /*x*/) const {}
};

/// A problem whose objective is the mean of squared residuals, for local least-squares methods.
class LeastSquaresProblem : public Problem {
 public:
  virtual std::size_t residual_count() const = 0;
  /// The residuals of `count` points (1..batch_size()); out[k] holds residual_count() values.
  virtual void residuals(const double* const* x, std::size_t count, double* const* out) const = 0;
  /// The residuals of x.size() points (out[k] holds residual_count() values) on `threads`
  /// workers; by default batches of batch_size(), one task each. The same values as residuals().
  virtual void residuals_population(const std::vector<const double*>& x,
                                    const std::vector<double*>& out, int threads) const;
  /// The residuals at x (r, residual_count() values) and forward differences along parameter
  /// axes, J[k][n] = (r_n(x + steps[k] e_columns[k]) - r_n(x)) / steps[k], every moved point
  /// valid, on `threads` workers: the Jacobian of a local method. By default from
  /// residuals_population of x and every moved point; a problem whose residuals are a sum of parts
  /// that each depend on a few parameters (MuscleOptimizerAdaptor: the muscles' torque shares) may
  /// compute a column from the one part that moves.
  virtual void residuals_and_differences(const double* x, const std::vector<std::size_t>& columns,
                                         const std::vector<double>& steps, double* r,
                                         const std::vector<double*>& J, int threads) const;
  /// A problem whose residuals are a sum of parts, each moved only by its own block of parameters
  /// and with constraints only within a block (MuscleOptimizerAdaptor: each muscle's torque share),
  /// may recombine feasible points block by block: x becomes the best point whose every block comes
  /// from one of `points` (complete()d, as a projection would choose its coordinates), e its
  /// evaluation. Returns false when the problem has no such structure (the default) or fewer than
  /// two points are given.
  virtual bool recombine_blocks(const std::vector<std::vector<double>>& /*points*/, int /*threads*/,
                                std::vector<double>& /*x*/, Evaluation& /*e*/) const {
    return false;
  }
  /// One name per parameter, for reports ("biceps.F_CEmax").
  virtual std::vector<std::string> parameter_names() const = 0;
  /// True for a parameter a local method must leave where it is (e.g. a delay of whole samples,
  /// on which the objective is flat between steps).
  virtual bool held(std::size_t /*parameter*/) const { return false; }
  /// Consecutive residuals that belong to one record (autocorrelation is not taken across them).
  virtual std::vector<std::size_t> record_sizes() const { return {residual_count()}; }
};

}  // namespace axo::ident
