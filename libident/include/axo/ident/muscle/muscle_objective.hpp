// The calibration objective, fast: the same psi -> torque model as
// ReferenceMuscleObjective (libmodels' ExcitationFilter, muscle_activation, HillMuscle and the
// Pigeon geometry, `docs/reference/model.md#emg-to-muscle-activation`), evaluated for up to
// kObjectiveLanes candidate parameter sets at once.
//
// What depends only on the recording is computed once, when the objective is built: per exercise
// and muscle the envelope psi on the grid (padded with zeros in front for the delay), the length
// change dl_PE and the moment arm r / 1000 at every grid instant. An evaluation then steps, per
// grid sample and muscle, the excitation filter, the activation and the Hill equilibrium (the
// safeguarded Newton of hill_muscle.hpp, the same template) on one SIMD lane per candidate, and
// accumulates the squared torque error in the Kin-Com window. Lanes are independent, so a
// candidate's objective does not depend on which lane or batch it runs in, nor on the thread
// count. Nothing is allocated inside the sample loop (a population allocates its task table once).
//
// The only numerical difference from the reference path is the exponential (a branch-free
// Cody-Waite/Taylor exp accurate to about 2 ulp, instead of std::exp) and floating-point
// contraction; a test holds the two to a relative 1e-9 on random parameter sets inside the bounds.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "axo/ident/muscle/muscle_calibration.hpp"

namespace axo::ident {

inline constexpr std::size_t kObjectiveLanes = 8;

/// One exercise prepared for the kernel (src/muscle/muscle_objective_kernel.hpp: the kernel's
/// internals are private to libident).
struct KernelExercise;

class FastMuscleObjective {
 public:
  explicit FastMuscleObjective(const CalibrationData& data, double sample_period_s = 0.01);
  FastMuscleObjective(const FastMuscleObjective&);
  FastMuscleObjective(FastMuscleObjective&&) noexcept;
  FastMuscleObjective& operator=(const FastMuscleObjective&);
  FastMuscleObjective& operator=(FastMuscleObjective&&) noexcept;
  ~FastMuscleObjective();
  std::size_t dimension() const { return models::kHillParameterCount * muscles_; }
  std::size_t muscles() const { return muscles_; }
  /// Fit MSE [N^2 m^2] of `count` candidates (1..kObjectiveLanes) and their constraint violation,
  /// as ReferenceMuscleObjective::operator() (infeasible or invalid: objective inf, no
  /// simulation). Thread-safe.
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const;
  Evaluation operator()(const std::vector<double>& x) const;
  /// evaluate() for any number of candidates, out[k] for x[k], on `threads` workers of the pool:
  /// one task per (batch of kObjectiveLanes feasible candidates, fit exercise), so that even one
  /// batch is shared by the threads; each candidate's squared errors are summed over the
  /// exercises in their order afterwards. Bit-identical to evaluate() for any thread count.
  void evaluate_population(const std::vector<const double*>& x, Evaluation* out, int threads) const;
  /// Variable projection of the forces. Every force of the Hill muscle scales with
  /// its F_CEmax and the equilibrium does not move, so the torque is linear in the muscles'
  /// F_CEmax: for the other parameters of x[k], the forces inside [force_lower, force_upper]
  /// (one bound per muscle) that fit best follow from a least squares of muscles() unknowns
  /// (optim/box_least_squares.hpp). out[k] is the fit MSE at those forces, written to
  /// forces[k * muscles() + m]; x[k]'s own F_CEmax only sets the scale the kernel runs at.
  /// Infeasible candidates as evaluate_population (their forces are left as they are in x).
  void evaluate_projected_population(const std::vector<const double*>& x, const double* force_lower,
                                     const double* force_upper, Evaluation* out, double* forces,
                                     int threads) const;
  /// The best recombination of points muscle by muscle. The torque is the sum of the
  /// muscles' shares, a muscle's share depends only on its own 13 parameters and scales with its
  /// F_CEmax, and the constraints are per muscle: so any choice of one point per muscle is a
  /// feasible candidate, scored exactly from each point's shares (simulated once, on all the fit
  /// samples) with the forces projected as in evaluate_projected_population. Every one of the
  /// P^muscles() choices is scored (its forces' least squares, from one Gram matrix of all the
  /// shares); `from[m]` is the point muscle m comes from in the best (the first such in
  /// lexicographic order of `from`, so that ties keep the earlier points), `forces` its forces,
  /// `mse` its fit MSE. Every point must be valid; P^muscles() at most 10^6. Bit-identical for any
  /// thread count.
  struct MuscleCombination {
    std::vector<std::size_t> from;
    std::vector<double> forces;
    double mse{};
  };
  MuscleCombination best_muscle_combination(const std::vector<const double*>& points,
                                            const double* force_lower, const double* force_upper,
                                            int threads) const;
  /// The squared-error sum, not divided, per candidate, over the fit exercises.
  std::size_t fit_samples() const { return fit_samples_; }
  /// The measured torque of all fit exercises' windows, in fit_residuals' order (fit_samples()
  /// values).
  std::vector<double> fit_measured_torque() const;
  /// The modelled torque of exercise `exercise`'s window for one valid candidate.
  std::vector<double> torque(const std::vector<double>& x, std::size_t exercise) const;
  /// Residuals (model - measured) of all fit exercises' windows, for `count` valid candidates;
  /// out[k] holds fit_samples() values.
  void fit_residuals(const double* const* x, std::size_t count, double* const* out) const;
  /// fit_residuals() for any number of valid candidates on `threads` workers, one task per
  /// (batch, fit exercise); the same values.
  void fit_residuals_population(const std::vector<const double*>& x,
                                const std::vector<double*>& out, int threads) const;
  /// The fit residuals at one valid x (r, fit_samples() values) and forward differences along
  /// parameter axes: J[k][n] = (r_n(x + steps[k] e_columns[k]) - r_n(x)) / steps[k], every moved
  /// point valid. The torque is a sum of the muscles' shares and a parameter moves only its own
  /// muscle's, so each column is that share's difference, from one-muscle kernel runs (seven moved
  /// points and x in each batch): 2/7 of the work of whole points on 4 muscles, 1/2 on 2, and
  /// free of the cancellation against the other shares. r is the sum of the shares at x (equal to
  /// fit_residuals' to rounding, not to the bit). One task per (fit exercise, batch);
  /// bit-identical for any thread count.
  void fit_residuals_and_differences(const double* x, const std::vector<std::size_t>& columns,
                                     const std::vector<double>& steps, double* r,
                                     const std::vector<double*>& J, int threads) const;
  /// 0 when x is feasible and the model is defined there; otherwise the violation (> 0).
  double violation(const double* x) const;
  /// Grid samples of the fit exercises (lead-in included): what one evaluation steps per muscle.
  std::size_t fit_grid_samples() const;
  /// Kin-Com samples of each fit exercise, in order: the residuals' records.
  std::vector<std::size_t> fit_record_sizes() const;

 private:
  /// Every point's every muscle's torque share on all the fit samples, vector p * muscles + m.
  std::vector<std::vector<double>> fit_shares(const std::vector<const double*>& points,
                                              int threads) const;
  std::size_t muscles_;
  double Ts_;
  /// The squared-error sum of fit exercise exercises_[e] for `count` valid candidates, per lane.
  void squared_errors(std::size_t e, const double* const* x, std::size_t count, double* se) const;
  /// out[k] for the infeasible candidates (inf, their violation) and 0 for the others, which are
  /// appended to `lanes` (their indices to `of`): only those are simulated.
  void screen_feasible(const std::vector<const double*>& x, Evaluation* out,
                       std::vector<const double*>& lanes, std::vector<std::size_t>& of) const;
  /// One pool task per (batch of kObjectiveLanes of `candidates`, fit exercise), the longest
  /// exercises first; task(f, b) gets the index into fit_exercises_ and the batch.
  void for_each_batch_and_exercise(
      std::size_t candidates, int threads,
      const std::function<void(std::size_t fit_exercise, std::size_t batch)>& task) const;
  std::vector<KernelExercise> exercises_;
  std::vector<std::size_t> fit_exercises_;  ///< indices into exercises_, in order
  std::vector<std::size_t> fit_offsets_;    ///< each fit exercise's first residual
  std::vector<std::size_t> by_length_;      ///< fit exercises, longest first (the tasks' order)
  std::size_t fit_samples_{0};
};

}  // namespace axo::ident
