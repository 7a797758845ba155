// Running a muscle calibration: a multistart over seeds of a method of optim/methods.hpp
// (each start runs the method's algorithms in turn on the muscle fit problem), written once against
// the algorithm interface (optim/optimizer.hpp); a checkpoint written atomically after every
// finished start and bound to everything the result depends on (the content of every input file,
// the effective configuration, the optimizer and its settings, the seed, the tool's version), so an
// interrupted run resumes where it stopped and produces the same result, and a checkpoint of other
// data or settings is refused, naming what changed. Progress per start (progress_meter.hpp); a stop
// request (interrupt.hpp) is honoured within one generation, LM iteration or batch of evaluations.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/optim/methods.hpp"
#include "axo/ident/run/progress_meter.hpp"
#include "axo/ident/run/start_distribution.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

/// What a calibration runs: the method (optim/methods.hpp: "cmaes-lm", the default of
/// axo-fit-muscle; "pso-lm"; "pso"; "nlopt") with its algorithms' settings, the number of starts,
/// the seed and the threads.
struct CalibrationRunSettings : OptimizerSettings {
  std::string method{"cmaes-lm"};  ///< the first of optimization_methods(), the tool's default
  int starts{200};                 ///< the thesis's multistart
  std::uint64_t seed{1};
  int threads{1};
  /// Optional, not part of the result: sees the best objective of the current start after every
  /// generation or iteration (axo-bench's time-to-precision figures).
  std::function<void(double best_objective)> on_generation;
};

struct StartResult {
  int start{};
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  std::vector<double> convergence;  ///< best objective after each generation / evaluation block
  std::vector<double> convergence_evaluations;  ///< evaluations spent at each convergence entry
  /// A global algorithm's best of each restart, for the polish to screen (not in the pack).
  std::vector<std::vector<double>> candidates;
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

/// axo-fit-muscle's defaults for a method and model (one place for both the tool and axo-bench):
/// the method's starts (optim/methods.hpp: the thesis's 200 for pso and nlopt, 1 for the polished
/// methods) and the algorithms' settings of `search`, the configuration's `search.<model>`
/// (configs/fit-muscle.json; why those values: docs/results/calibration-speed.md). Throws
/// std::invalid_argument for an unknown method or model.
CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model,
                                                    const OptimizerSettings& search);
/// The same with the built-in configuration's search settings.
CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model);

/// What a user sets (axo-fit-muscle's options); 0 means the method's default.
struct CalibrationOverrides {
  int starts{0};
  int generations{0};   ///< PSO
  long evaluations{0};  ///< CMA-ES, and the methods counted in evaluations
  int particles{PsoSettings{}.particles};
  int polish_iterations{0};  ///< 0: the configuration's (search.<model>.polish.iterations)
  std::uint64_t seed{1};
  int threads{1};
};

/// default_calibration_settings(method, model, search) with the user's overrides (a PSO ring
/// never wider than the swarm).
CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& overrides,
                                            const OptimizerSettings& search);
/// The same with the built-in configuration's search settings.
CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& overrides);

/// The method, its algorithms and every setting the result depends on, by name (with the starts
/// and the seed): the pack's `optimizer` block and the checkpoint's identity.
nlohmann::json optimizer_record(const CalibrationRunSettings& s);
/// The method in words ("our CMA-ES, then Ceres LM polish").
std::string method_description(const CalibrationRunSettings& s);
/// True when the method ends in the least-squares polish (its result then has standard errors).
bool method_polishes(const CalibrationRunSettings& s);

/// What a calibration's result depends on, one member per component, stored in its checkpoint:
/// "tool_version", "model", "emg_mode", "configuration" (the effective configuration: the built-in
/// configs/fit-muscle.json merged with --config), "optimizer" (optimizer_record: not the thread
/// count, which does not change the result) and "inputs" (path and
/// SHA-256 of every input file, as hashed_inputs() gives them).
nlohmann::json calibration_identity(const CalibrationRunSettings& s, const std::string& model,
                                    bool thesis_emg_mode, const nlohmann::json& configuration,
                                    const std::vector<models::PackInput>& inputs);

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
CalibrationRun run_calibration(const ReferenceMuscleObjective& problem,
                               const CalibrationRunSettings& s,
                               const CalibrationCheckpoint& checkpoint,
                               const std::atomic<bool>& stop,
                               ProgressMode progress = ProgressMode::quiet);

/// An error on some process of a distributed calibration, known to all of them after the gather
/// (every process throws it; the tool prints it once, on rank 0).
class DistributedRunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// run_calibration spread over the processes of `distribution` (run/start_distribution.hpp):
/// each runs its starts (k mod K = rank), checkpointing each start in its own file
/// `checkpoint_folder/start-<k>.json` (a checkpoint of `identity` holding that start, finished or
/// under way; "" for none), so a killed job resumes with any process count; then all gather every
/// start in start order. The result equals run_calibration's for the same settings (and so does
/// the pack); `finished_at_s` and `best_after` stay empty. A problem on any process (a checkpoint
/// refused, say) is thrown on every process as DistributedRunError naming the rank; a stop on
/// any process makes the run interrupted on all.
CalibrationRun run_calibration_distributed(const ReferenceMuscleObjective& problem,
                                           const CalibrationRunSettings& s,
                                           const std::string& checkpoint_folder,
                                           const nlohmann::json& identity,
                                           const StartDistribution& distribution,
                                           const std::atomic<bool>& stop,
                                           ProgressMode progress = ProgressMode::quiet);

/// The file of start `start` in a distributed run's checkpoint folder.
std::string start_checkpoint_path(const std::string& folder, int start);

}  // namespace axo::ident
