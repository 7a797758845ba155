// Covariance matrix adaptation evolution strategy, bounded and constrained: the
// (mu/mu_w, lambda)-CMA-ES of Hansen's tutorial (arXiv:1604.00772, Table 1 defaults: weighted
// recombination, cumulative step-size adaptation, rank-one and rank-mu covariance updates), run in
// coordinates normalised to [0, 1] per parameter so that ranges of different magnitude (a force
// in newtons beside a fraction) get the same initial step.
//
// Bounds: a sample outside the box is evaluated at its projection onto the box, and ranks as if
// its objective were increased by penalty x (squared distance to the box) x |f| (a standard
// repair-and-penalise scheme; the penalty only orders samples, it never enters the result).
// Constraints: Deb's feasibility rules order the samples (as in our PSO). Restarts: when the step
// size collapses or the best stalls for `stall_generations`, the strategy restarts from a new
// random mean with twice the population (IPOP), until the evaluation budget is spent.
// `diagonal` makes it sep-CMA-ES (Ros and Hansen, PPSN 2008): the covariance kept diagonal, its
// learning rates c1 and c_mu times (D + 2) / 3, so that a short run in many dimensions learns the
// coordinates' scales (the full matrix needs on the order of D^2 / mu_eff generations).
//
// The population is evaluated `batch` at a time on `threads` threads; all random numbers are
// drawn serially from the seed, so the result is the same for any thread count. A run stopped on
// request returns its state between two generations; given back, it continues to the very result
// an uninterrupted run gives.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "axo/ident/optim/optimizer.hpp"
#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

struct CmaEsSettings {
  int population{0};         ///< lambda; 0 = 4 + floor(3 ln D), rounded up to a multiple of `batch`
  double initial_step{0.3};  ///< sigma_0 in normalised coordinates
  long max_evaluations{20000};
  int stall_generations{0};  ///< 0 = 10 + 30 D / lambda generations without 1e-6 improvement
  double min_step{1e-9};
  double penalty{1e3};
  std::uint64_t seed{1};
  int threads{1};
  /// Where the first run starts (a population prior, muscle_prior.hpp): its mean and a step per
  /// coordinate, in the problem's units; empty: a uniform random mean and initial_step in every
  /// coordinate. Restarts after the first draw their mean at random, as without a prior.
  std::vector<double> initial_mean, initial_steps;
  /// As a method's algorithm (CmaEsOptimizer): search on at most this many fit samples, the first
  /// part of every fit record (0: all of them); optim/optimizer.hpp early_fit_samples.
  std::size_t early_fit_samples{0};
  /// With early_fit_samples: as few records as leave each at least this many samples (0: every
  /// record's first part); optim/optimizer.hpp early_min_record_samples.
  std::size_t early_min_record_samples{0};
  /// With early_fit_samples: search on the objective with its linear parameters projected out
  /// (the muscles' forces; optim/optimizer.hpp early_projects_linear_parameters).
  bool early_projection{false};
  /// At most this many evaluations per run (0: a run goes on until it converges or stalls); a run
  /// cut by it restarts with the same population (several shorter runs give several candidates
  /// for the polish), one that converged or stalled with twice the population (IPOP).
  long run_evaluations{0};
  /// sep-CMA-ES: a diagonal covariance, learnt (D + 2) / 3 times faster.
  bool diagonal{false};
};

struct CmaEsResult {
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  int restarts{};
  /// The best point of each run (the first and every restart), feasible ones only.
  std::vector<std::vector<double>> restart_best;
  std::vector<double> best_per_generation;
  bool interrupted{false};  ///< stopped on request before the budget was spent
  /// When interrupted: the strategy between two generations (mean, step, paths, covariance, the
  /// random stream, the best so far), to continue exactly where it stopped.
  nlohmann::json state;
};

/// Stopping and continuing a run: `stop` is polled before each generation; `resume` is the
/// `state` of an interrupted run with the same settings, bounds and objective.
struct CmaEsControl {
  const std::atomic<bool>* stop{nullptr};
  const nlohmann::json* resume{nullptr};
  /// Optional, not part of the result: the best point so far, after every generation.
  std::function<void(const std::vector<double>& x)> on_best_point;
};

class CmaEs {
 public:
  /// Throws std::invalid_argument naming the first setting out of range.
  explicit CmaEs(const CmaEsSettings& settings);
  /// `on_generation` (optional) sees the evaluations so far and the best.
  CmaEsResult minimize(const BatchBlackBox& f, std::size_t batch, const std::vector<double>& lower,
                       const std::vector<double>& upper,
                       const std::function<void(long, const Evaluation&)>& on_generation = {},
                       const CmaEsControl& control = {}) const;
  /// The same, each generation handed to `f` at once (which spreads it over the worker pool); the
  /// population is rounded up to a multiple of `batch` as above.
  CmaEsResult minimize_population(
      const PopulationEvaluator& f, std::size_t batch, const std::vector<double>& lower,
      const std::vector<double>& upper,
      const std::function<void(long, const Evaluation&)>& on_generation = {},
      const CmaEsControl& control = {}) const;
  const CmaEsSettings& settings() const { return s_; }

 private:
  CmaEsSettings s_;
};

/// CMA-ES as an algorithm of a method (methods.hpp); the run's seed and threads replace the
/// settings'. A stopped run's state is the strategy between two generations and the evaluations
/// spent after each generation so far: resumed, it continues to the uninterrupted result.
class CmaEsOptimizer final : public Optimizer {
 public:
  explicit CmaEsOptimizer(const CmaEsSettings& settings);
  std::string name() const override { return "cmaes"; }
  std::string description() const override { return "our CMA-ES"; }
  std::string label() const override { return "CMA-ES"; }
  nlohmann::json settings() const override;
  double budget() const override { return static_cast<double>(s_.max_evaluations); }
  std::string budget_unit() const override { return "evaluations"; }
  std::string describe_state(const nlohmann::json& state) const override;
  OptimizerResult minimize(const Problem& problem, const OptimizerRun& run) const override;
  std::size_t early_fit_samples() const override { return s_.early_fit_samples; }
  std::size_t early_min_record_samples() const override { return s_.early_min_record_samples; }
  bool early_projects_linear_parameters() const override { return s_.early_projection; }

 private:
  CmaEsSettings s_;
};

}  // namespace axo::ident
