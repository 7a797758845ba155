// Particle swarm optimisation, bounded and constrained (the thesis used PaGMO's PSO).
//
// Variant: PaGMO's default (variant 5, Clerc's constriction form with an lbest ring):
//   v <- omega [v + eta1 r1 (p_best - x) + eta2 r2 (l_best - x)],  x <- x + v
// with r1, r2 uniform per particle and dimension, |v| limited to max_velocity x (upper - lower)
// per dimension, and l_best the best of each particle's ring neighbourhood (the particle and its
// `neighbours` nearest indices on a ring). Defaults are PaGMO's: 25 particles, 500 generations,
// omega 0.7298, eta1 = eta2 = 2.05, max velocity 0.5 of the range, ring of 4.
//
// Bounds: a coordinate that leaves its interval is put on the bound and its velocity zeroed.
// Constraints (g_i(x) <= 0): Deb's feasibility rules decide every comparison: a feasible point
// beats an infeasible one, two feasible points compare by objective, two infeasible ones by total
// violation. No penalty weight to tune.
//
// The swarm is evaluated in parallel on `threads` threads; all random numbers are drawn serially
// from per-particle streams of the seed, and evaluations are pure, so the result is bit-for-bit
// the same for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "axo/ident/optim/optimizer.hpp"
#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

struct PsoSettings {
  int particles{25};
  int generations{500};
  double omega{0.7298};
  double eta1{2.05}, eta2{2.05};
  double max_velocity{0.5};  ///< fraction of each range
  int neighbours{4};
  std::uint64_t seed{1};
  int threads{1};
};

struct PsoResult {
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  std::vector<double> best_per_generation;  ///< the convergence history (objective of the best)
};

class ParticleSwarm {
 public:
  /// Throws std::invalid_argument naming the first setting out of range.
  explicit ParticleSwarm(const PsoSettings& settings);
  /// Throws std::invalid_argument when the bounds are empty, of different sizes, or not
  /// lower < upper. `on_generation` (optional) sees the generation and the best so far.
  PsoResult minimize(const BlackBox& f, const std::vector<double>& lower,
                     const std::vector<double>& upper,
                     const std::function<void(int, const Evaluation&)>& on_generation = {}) const;
  /// The same, evaluating the swarm `batch` particles at a time (batches dealt to the threads in
  /// turn); the result does not depend on `batch` or the thread count.
  PsoResult minimize(const BatchBlackBox& f, std::size_t batch, const std::vector<double>& lower,
                     const std::vector<double>& upper,
                     const std::function<void(int, const Evaluation&)>& on_generation = {}) const;
  /// The same, the whole swarm handed to `f` at once (which spreads it over the worker pool).
  PsoResult minimize_population(
      const PopulationEvaluator& f, const std::vector<double>& lower,
      const std::vector<double>& upper,
      const std::function<void(int, const Evaluation&)>& on_generation = {}) const;
  const PsoSettings& settings() const { return s_; }

 private:
  PsoSettings s_;
};

/// The swarm as an algorithm of a method (methods.hpp); the run's seed and threads replace the
/// settings'. A stopped swarm keeps no state: a rerun starts the swarm afresh.
class PsoOptimizer final : public Optimizer {
 public:
  explicit PsoOptimizer(const PsoSettings& settings);
  std::string name() const override { return "pso"; }
  std::string description() const override { return "our PSO (PaGMO's default variant)"; }
  std::string label() const override { return "PSO"; }
  nlohmann::json settings() const override;
  double budget() const override { return s_.generations; }
  std::string budget_unit() const override { return "generations"; }
  OptimizerResult minimize(const Problem& problem, const OptimizerRun& run) const override;

 private:
  PsoSettings s_;
};

}  // namespace axo::ident
