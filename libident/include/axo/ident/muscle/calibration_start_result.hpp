// The result of one start of a muscle calibration, and of the whole multistart.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "axo/ident/optim/problem.hpp"

namespace axo::ident {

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

}  // namespace axo::ident
