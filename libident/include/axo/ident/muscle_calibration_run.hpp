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

#include "axo/ident/muscle_calibration.hpp"

namespace axo::ident {

enum class MuscleOptimizer { pso, nlopt };

struct CalibrationRunSettings {
  MuscleOptimizer optimizer{MuscleOptimizer::pso};
  int starts{200};  ///< the thesis's multistart
  std::uint64_t seed{1};
  PsoSettings pso{};  ///< PaGMO's defaults; seed and threads are set per start
  int nlopt_evaluations{2000};
  int threads{1};
  std::string checkpoint;  ///< path, or empty for none
};

struct StartResult {
  int start{};
  std::vector<double> x;
  Evaluation best;
  long evaluations{};
  std::vector<double> convergence;  ///< best objective after each generation / evaluation block
};

struct CalibrationRun {
  std::vector<StartResult> starts;  ///< in start order
  std::size_t best{};               ///< index into starts (Deb's rules)
  bool interrupted{false};
  int resumed_from{0};  ///< starts read back from the checkpoint
};

/// A fingerprint of what determines the result (settings and data), stored in the checkpoint: a
/// checkpoint of another run is refused rather than mixed in.
std::string calibration_fingerprint(const CalibrationRunSettings& s, const CalibrationData& data);

/// Runs (or resumes) the multistart. `stop` is polled between starts (SIGINT); `progress` gets a
/// line to show. Throws std::runtime_error on a checkpoint that belongs to another run.
CalibrationRun run_calibration(const MuscleCalibrationProblem& problem,
                               const CalibrationRunSettings& s, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& progress = {});

}  // namespace axo::ident
