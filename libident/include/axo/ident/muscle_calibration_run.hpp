// Running a muscle calibration (issue 4): a multistart over seeds with our PSO or an NLopt local
// search (COBYLA, which takes the inequality constraints itself) from seeded random points; a
// checkpoint written atomically after every finished start, so an interrupted run resumes where it
// stopped and produces the same result; a progress line on a terminal.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/cma_es.hpp"
#include "axo/ident/muscle_calibration.hpp"
#include "axo/ident/muscle_objective.hpp"

namespace axo::ident {

/// pso: ours, PaGMO's variant; nlopt: COBYLA from seeded random starts; pso_lm: each start a PSO,
/// then the Ceres Levenberg-Marquardt polish (muscle_polish.hpp); cmaes_lm (the default): each
/// start our CMA-ES (cma_es.hpp), then the same polish.
enum class MuscleOptimizer { pso, nlopt, pso_lm, cmaes_lm };

const char* to_string(MuscleOptimizer o);
MuscleOptimizer parse_muscle_optimizer(const std::string& name);  ///< throws std::invalid_argument

struct CalibrationRunSettings {
  MuscleOptimizer optimizer{MuscleOptimizer::pso};
  int starts{200};  ///< the thesis's multistart
  std::uint64_t seed{1};
  PsoSettings pso{};  ///< PaGMO's defaults; seed and threads are set per start
  int nlopt_evaluations{2000};
  int polish_iterations{100};  ///< pso_lm, cmaes_lm: Levenberg-Marquardt iterations per start
  CmaEsSettings cmaes{};       ///< cmaes_lm; seed and threads are set per start
  int threads{1};
  std::string checkpoint;  ///< path, or empty for none
  /// Optional, not part of the result: sees the best objective of the current start after every
  /// PSO generation (axo-bench's time-to-precision figures).
  std::function<void(double best_objective)> on_generation;
};

struct StartResult {
  int start{};
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  std::vector<double> convergence;  ///< best objective after each generation / evaluation block
  std::vector<double> convergence_evaluations;  ///< evaluations spent at each convergence entry
};

struct CalibrationRun {
  std::vector<StartResult> starts;  ///< in start order
  std::size_t best{};               ///< index into starts (Deb's rules)
  bool interrupted{false};
  int resumed_from{0};  ///< starts read back from the checkpoint
  /// Seconds from the call to the end of each start run in it (not those read back), and the best
  /// objective then: for time-to-precision figures.
  std::vector<double> finished_at_s, best_after;
};

/// axo-fit-muscle's defaults for an optimizer and model (one place for both the tool and
/// axo-bench): pso and nlopt as the thesis (200 starts; PSO 25 x 500); pso-lm one PSO of
/// 25 x 500, cmaes-lm one CMA-ES (population 24, sigma_0 0.5) of 5000 evaluations for the
/// 2-muscle and 20000 for the 4-muscle model, each polished by up to 100 LM iterations
/// (measured: README).
CalibrationRunSettings default_calibration_settings(MuscleOptimizer optimizer,
                                                    const std::string& model);

/// A fingerprint of what determines the result (settings and data), stored in the checkpoint: a
/// checkpoint of another run is refused rather than mixed in.
std::string calibration_fingerprint(const CalibrationRunSettings& s, const CalibrationData& data);

/// Runs (or resumes) the multistart. `stop` is polled between starts (SIGINT); `progress` gets a
/// line to show. Throws std::runtime_error on a checkpoint that belongs to another run.
CalibrationRun run_calibration(const MuscleCalibrationProblem& problem,
                               const CalibrationRunSettings& s, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& progress = {});

}  // namespace axo::ident
