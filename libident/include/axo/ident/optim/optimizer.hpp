// An optimization algorithm (PSO, CMA-ES, NLopt's COBYLA, the Levenberg-Marquardt polish): one
// interface, one header/source pair per algorithm. An algorithm minimizes a Problem
// (problem.hpp) from a seed, may start from a point (a local method polishing a global one's
// result), polls a stop flag, reports progress, and when stopped returns where it stood so that a
// later run continues to the result an uninterrupted run gives.
//
// The multistart, its checkpoints and the pack's optimizer block are written once against this
// interface (muscle/muscle_calibration_run.hpp); the methods a user can name are the table of
// methods.hpp, each a sequence of algorithms (cmaes-lm: CMA-ES, then the LM polish).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

struct OptimizerRun {
  std::uint64_t seed{1};
  int threads{1};
  /// Polled once per generation or iteration; when set the run returns `interrupted`.
  const std::atomic<bool>* stop{nullptr};
  /// Where a local method starts (the previous algorithm's best); global methods ignore it.
  const std::vector<double>* start{nullptr};
  /// The `state` an interrupted run of the same algorithm returned, to continue from; or null.
  const nlohmann::json* resume{nullptr};
  /// Optional: after each generation or iteration, the work done (in budget units), the best so
  /// far, and a short status ("generation 12").
  std::function<void(double done, const Evaluation& best, const std::string& status)> on_progress;
  /// Optional: the algorithm found, once running, that it needs another total than budget()
  /// (the LM polish without a recombination to polish: half); the progress is measured against it.
  std::function<void(double budget)> on_budget;
  /// Other points a local method may try first (a global method's best of each restart): it
  /// screens them with a few iterations on `screen` (or the problem) and goes on from the best.
  const std::vector<std::vector<double>>* candidates{nullptr};
  const Problem* screen{nullptr};
  /// Optional, not part of the result: a global method's best point so far, after each
  /// generation (for time-to-precision figures when it searches on an early objective).
  std::function<void(const std::vector<double>& x)> on_best_point;
};

struct OptimizerResult {
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  std::vector<double> convergence;              ///< best objective after each generation
  std::vector<double> convergence_evaluations;  ///< evaluations spent at each entry
  bool interrupted{false};
  nlohmann::json state;  ///< when interrupted: what `resume` needs (null: the run starts afresh)
  /// A global method's distinct results (its best of each restart), for a local method after it.
  std::vector<std::vector<double>> candidates;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  /// Short name, in packs and checkpoints ("cmaes").
  virtual std::string name() const = 0;
  /// In words, for packs' notes ("our CMA-ES").
  virtual std::string description() const = 0;
  /// For the progress line ("CMA-ES").
  virtual std::string label() const = 0;
  /// Every setting the result depends on, by name (keys unique across algorithms).
  virtual nlohmann::json settings() const = 0;
  /// The budget the progress is measured against, and its unit ("evaluations").
  virtual double budget() const = 0;
  virtual std::string budget_unit() const = 0;
  /// Where an interrupted run stood, in words ("CMA-ES evaluation 4008").
  virtual std::string describe_state(const nlohmann::json& state) const;
  virtual OptimizerResult minimize(const Problem& problem, const OptimizerRun& run) const = 0;
  /// At most this many fit samples scored (a cheaper early objective the caller builds, e.g. the
  /// first part of every record); 0: the whole objective. The result is rescored on the whole.
  virtual std::size_t early_fit_samples() const { return 0; }
  /// With early_fit_samples: spread them over as many records from the first as leave each at
  /// least this many (0: the first part of every record).
  virtual std::size_t early_min_record_samples() const { return 0; }
  /// With early_fit_samples: the early objective projects out the parameters on which the
  /// residuals depend linearly (variable projection; Problem::complete writes them).
  virtual bool early_projects_linear_parameters() const { return false; }
};

}  // namespace axo::ident
