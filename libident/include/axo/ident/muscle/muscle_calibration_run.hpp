// Running a muscle calibration (the settings: calibration_settings.hpp; the checkpoint:
// calibration_checkpoint.hpp): a multistart over seeds of a method of optim/methods.hpp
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

#include "axo/ident/muscle/calibration_checkpoint.hpp"
#include "axo/ident/muscle/calibration_settings.hpp"
#include "axo/ident/muscle/calibration_start_result.hpp"
#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/optim/methods.hpp"
#include "axo/ident/run/progress_meter.hpp"
#include "axo/ident/run/start_distribution.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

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
