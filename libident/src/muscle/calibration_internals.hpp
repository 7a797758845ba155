// The muscle calibration run's internals, private to libident: one start of a method
// (calibration_start.cpp), the checkpoint's format (calibration_checkpoint.cpp); shared by the
// multistart (muscle_calibration_run.cpp) and its spread over a job (calibration_distributed.cpp).
#pragma once

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"

namespace axo::ident::detail {

/// The checkpoint format this tool writes and reads (3: a start under way is its algorithm's index,
/// state and the result before it, whatever the method).
inline constexpr int kCheckpointVersion = 4;  ///< 4: inputs matched by content, in order

/// What one start needs besides the problem: the stop flag and where its progress goes.
struct StartContext {
  const std::atomic<bool>& stop;
  ProgressMode mode;
  std::string label;  ///< "start 1/1"
  const MuscleOptimizerAdaptor* early{
      nullptr};  ///< the cheaper early objective, if the method has one
};

/// The early objective an algorithm of the method asks for (optimizer.hpp early_fit_samples),
/// built once per run; empty when none asks or the data hold no more samples.
struct EarlyProblem {
  std::unique_ptr<CalibrationData> data;
  std::unique_ptr<FastMuscleObjective> objective;
  std::unique_ptr<MuscleOptimizerAdaptor> problem;
};

/// The early objective an algorithm of the method asks for, built once per run.
EarlyProblem early_problem(const CalibrationData& full, const FastMuscleObjective& whole,
                           const OptimizerSequence& algorithms);

/// "best objective 12.3 N^2 m^2", or the violation while nothing is feasible.
std::string objective_text(const Evaluation& best);

/// A start under way that stopped: the algorithm it stopped in, that algorithm's state (or null:
/// it starts again), and the result of the algorithms before it (or null).
struct StartPartial {
  int start{};
  std::size_t algorithm{};
  nlohmann::json state, result;
};

/// The algorithms of the method, one after another on one start, each from the previous one's
/// best (a local method only from a feasible one); the result is the best seen, its convergence
/// the algorithms' in turn. Returns the result, or sets `stopped` where the start stood.
StartResult run_start(const MuscleOptimizerAdaptor& problem, const CalibrationRunSettings& s,
                      const OptimizerSequence& algorithms, int start, const StartContext& c,
                      const StartPartial* resume, std::optional<StartPartial>& stopped);

nlohmann::json to_json(const StartResult& r);
StartResult from_json(const nlohmann::json& j);
nlohmann::json to_json(const StartPartial& p);
StartPartial partial_from_json(const nlohmann::json& j);

/// Writes the checkpoint (atomically): its identity, the finished starts and the one under way.
void write_checkpoint(const CalibrationCheckpoint& checkpoint,
                      const std::vector<StartResult>& starts, const nlohmann::json& partial);

/// Where a start under way stands, in words ("start 1 at CMA-ES evaluation 4000"); "" for none.
std::string partial_text(const nlohmann::json& partial, const CalibrationRunSettings* s);

}  // namespace axo::ident::detail
