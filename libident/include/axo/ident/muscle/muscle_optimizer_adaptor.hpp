// The muscle calibration as an optimization problem (optim/problem.hpp): the batched objective
// kernel (muscle_objective.hpp) over the bounds of the model setup, its fit residuals for the
// Levenberg-Marquardt polish, the parameters' names ("biceps.F_CEmax"), and the delays d held by
// local methods (integers of grid samples: the objective is flat between them).
#pragma once

#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

/// Parameter names in x's order, e.g. "biceps.F_CEmax".
std::vector<std::string> muscle_parameter_names(const MuscleModelSetup& setup);

/// Whether the problem's objective is the model's at x (`as_given`) or the best over the muscles'
/// forces F_CEmax inside their bounds, the others as in x (`projected`: variable projection,
/// FastMuscleObjective::evaluate_projected_population; complete() then writes those forces).
enum class ForceHandling { as_given, projected };

class MuscleOptimizerAdaptor final : public LeastSquaresProblem {
 public:
  /// Both must outlive the problem.
  MuscleOptimizerAdaptor(const FastMuscleObjective& objective, const MuscleModelSetup& setup,
                         ForceHandling forces = ForceHandling::as_given);
  std::size_t dimension() const override { return objective_.dimension(); }
  std::vector<double> lower() const override;
  std::vector<double> upper() const override;
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const override;
  std::size_t batch_size() const override { return kObjectiveLanes; }
  /// One task per (batch, fit exercise): even a single batch is shared by the threads.
  void evaluate_population(const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out,
                           int threads) const override;
  double violation(const double* x) const override { return objective_.violation(x); }
  std::size_t residual_count() const override { return objective_.fit_samples(); }
  void residuals(const double* const* x, std::size_t count, double* const* out) const override {
    objective_.fit_residuals(x, count, out);
  }
  void residuals_population(const std::vector<const double*>& x, const std::vector<double*>& out,
                            int threads) const override {
    objective_.fit_residuals_population(x, out, threads);
  }
  /// Each column from its own muscle's torque share alone
  /// (FastMuscleObjective::fit_residuals_and_differences).
  void residuals_and_differences(const double* x, const std::vector<std::size_t>& columns,
                                 const std::vector<double>& steps, double* r,
                                 const std::vector<double*>& J, int threads) const override {
    objective_.fit_residuals_and_differences(x, columns, steps, r, J, threads);
  }
  /// Muscle by muscle (FastMuscleObjective::best_muscle_combination), the forces chosen inside
  /// their bounds; x is then a point of this problem whatever its ForceHandling. Infeasible points
  /// are left out.
  bool recombine_blocks(const std::vector<std::vector<double>>& points, int threads,
                        std::vector<double>& x, Evaluation& e) const override;
  std::vector<std::string> parameter_names() const override;
  bool held(std::size_t parameter) const override;
  std::vector<std::size_t> record_sizes() const override;
  const FastMuscleObjective& objective() const { return objective_; }
  /// Throws std::invalid_argument when x does not have dimension() values.
  void complete(std::vector<double>& x) const override;

 private:
  const FastMuscleObjective& objective_;
  const MuscleModelSetup& setup_;
  ForceHandling forces_;
  std::vector<double> force_lower_, force_upper_;  ///< per muscle
};

}  // namespace axo::ident
