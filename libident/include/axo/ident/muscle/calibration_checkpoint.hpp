// A muscle calibration's checkpoint: what the result depends on (its identity: the content of
// every input file, the effective configuration, the method and its settings, the seed, the
// tool's version), the starts already finished and the one under way; read back only for a run of
// the same identity, naming what changed otherwise. Written atomically after every finished start.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/muscle/calibration_settings.hpp"
#include "axo/ident/muscle/calibration_start_result.hpp"
#include "axo/ident/optim/problem.hpp"
#include "axo/models/pack/pack_envelope.hpp"

namespace axo::ident {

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

/// Checks what a checkpoint read back holds before it is trusted: every finished start's point
/// (and that of a partial start's result) has problem.dimension() finite values within the
/// problem's bounds, no objective is NaN (infinite: no feasible point was found), the numbers of a
/// partial start's state are finite, and the best finished start's objective, recomputed from its
/// point, agrees with the recorded one to `relative_tolerance`. Throws InputError naming the file,
/// the start and the value.
void check_resumed_state(const CalibrationCheckpoint& c, const LeastSquaresProblem& problem,
                         double relative_tolerance = 1e-6);

/// What a checkpoint holds, in words ("1 finished start and start 2 at CMA-ES evaluation 4008"),
/// or "" when it holds nothing.
std::string checkpoint_summary(const CalibrationCheckpoint& c);

/// The differences between two identities in words, one per entry (empty when they agree).
std::vector<std::string> identity_differences(const nlohmann::json& before,
                                              const nlohmann::json& now);

}  // namespace axo::ident
