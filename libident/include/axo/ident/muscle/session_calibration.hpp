// One run of axo-fit-muscle as a library call: everything that can be refused checked first (the
// output folder, the settings, the configuration, the manifest and its files, the checkpoint),
// then the alignment, the calibration (resumed from its checkpoint) and the pack, written
// atomically; the checkpoint removed once the pack is written.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_calibration_run.hpp"

namespace axo::ident {

struct SessionCalibrationRequest {
  std::string session;  ///< the manifest
  std::string model{"2-muscle"};
  std::string method{"cmaes-lm"};
  CalibrationOverrides overrides;
  bool thesis_emg_mode{false};
  std::string config_path;  ///< merged over configs/fit-muscle.json; "" for none
  /// Earlier wearers' muscle packs: the CMA-ES starts from their prior (muscle_prior.hpp);
  /// cmaes-lm only. They are inputs: hashed into the checkpoint's identity and the pack.
  std::vector<std::string> prior_packs;
  std::string out;  ///< the pack
  /// "" for OUT.checkpoint.json (one process) or the folder OUT.checkpoints (under MPI: one file
  /// per start)
  std::string checkpoint;
  bool restart{false};  ///< discard an existing checkpoint first
  /// Write the pack even when it is poor (pack_quality.hpp), marked so; without it a poor pack is
  /// not written and the finished calibration stays in the checkpoint.
  bool accept_poor{false};
  bool quiet{false};    ///< no progress lines
  std::string command;  ///< recorded in the pack (leave out what the result does not depend on)
  /// The processes the starts are spread over (null: this one alone). Under a job of several,
  /// only rank 0 says anything and writes the pack; every process returns the same outcome.
  const StartDistribution* distribution{nullptr};
};

struct SessionCalibrationOutcome {
  bool interrupted{false};
  /// When interrupted: what was kept and how to go on, in words (for stderr).
  std::string interruption;
  /// The pack was poor and not written (no accept_poor); `verdict` says why.
  bool poor_not_written{false};
  std::string verdict;  ///< the closing verdict line (quality_verdict_line), also said
};

/// Runs the request; `say` receives each line for stdout (the alignment of each exercise, a
/// resumed checkpoint, the result). Throws InputError (and other std::exceptions) for what it
/// refuses, Interrupted when stopped before the calibration started.
SessionCalibrationOutcome calibrate_session(const SessionCalibrationRequest& request,
                                            const std::function<void(const std::string&)>& say);

}  // namespace axo::ident
