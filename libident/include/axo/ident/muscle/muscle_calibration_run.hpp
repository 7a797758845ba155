// Running a muscle calibration (issue 4): a multistart over seeds with our PSO or an NLopt local
// search (COBYLA, which takes the inequality constraints itself) from seeded random points; a
// checkpoint written atomically after every finished start and bound to everything the result
// depends on (the content of every input file, the effective configuration, the optimizer and its
// settings, the seed, the tool's version), so an interrupted run resumes where it stopped and
// produces the same result, and a checkpoint of other data or settings is refused, naming what
// changed. Progress per start (progress_meter.hpp); a stop request (interrupt.hpp) is honoured
// within one generation, LM iteration or batch of evaluations.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/optim/cma_es.hpp"
#include "axo/ident/run/progress_meter.hpp"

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
  int resumed_from{0};              ///< starts read back from the checkpoint
  std::string interrupted_partial;  ///< where the interrupted start stands, in words, or ""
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

/// What a calibration's result depends on, one member per component, stored in its checkpoint:
/// "tool_version", "model", "emg_mode", "configuration" (the effective configuration: the built-in
/// configs/fit-muscle.json merged with --config), "optimizer" (name, starts, seed and every
/// setting; not the thread count, which does not change the result) and "inputs" (path and
/// SHA-256 of every input file, as input_records() gives them).
nlohmann::json calibration_identity(const CalibrationRunSettings& s, const std::string& model,
                                    bool thesis_emg_mode, const nlohmann::json& configuration,
                                    const nlohmann::json& input_records);

/// A calibration's checkpoint: where it is written, what it is bound to, and the starts already
/// finished (read back by read_calibration_checkpoint).
struct CalibrationCheckpoint {
  std::string path;  ///< empty: no checkpoint
  nlohmann::json identity;
  std::vector<StartResult> finished;
  /// The start under way when it was written (cmaes-lm: the CMA-ES state between two
  /// generations, or the search's result before the polish; pso-lm: the latter), or null.
  nlohmann::json partial;
};

/// Reads the checkpoint at `path` for a run of `identity`: no finished starts when the file does
/// not exist. Throws InputError naming the file when it is not a readable checkpoint, or, when it
/// belongs to another calibration, naming each thing that changed (an input file's content, an
/// option, the configuration, the tool's version) and how to start afresh (--restart).
CalibrationCheckpoint read_calibration_checkpoint(const std::string& path,
                                                  const nlohmann::json& identity);

/// What a checkpoint holds, in words ("1 finished start and start 2 at CMA-ES evaluation 4008"),
/// or "" when it holds nothing.
std::string checkpoint_summary(const CalibrationCheckpoint& c);

/// The differences between two identities in words, one per entry (empty when they agree).
std::vector<std::string> identity_differences(const nlohmann::json& before,
                                              const nlohmann::json& now);

/// Runs (or resumes from `checkpoint.finished` and `checkpoint.partial`) the multistart,
/// rewriting the checkpoint after each finished start. `stop` is polled every generation, LM
/// iteration or evaluation batch: the run returns with `interrupted` set, its finished starts in
/// the checkpoint and, for cmaes-lm and pso-lm, where the start under way stood, so that the same
/// command continues it to the result an uninterrupted run gives. Progress goes to stderr in
/// `progress` mode.
CalibrationRun run_calibration(const MuscleCalibrationProblem& problem,
                               const CalibrationRunSettings& s,
                               const CalibrationCheckpoint& checkpoint,
                               const std::atomic<bool>& stop,
                               ProgressMode progress = ProgressMode::quiet);

}  // namespace axo::ident
