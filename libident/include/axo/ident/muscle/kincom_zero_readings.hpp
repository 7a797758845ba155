// Where the Kin-Com reads zero. The dynamometer reports the force's magnitude in the exercise's
// direction, never below zero (`docs/reference/formats.md#kin-com-export`): where the wearer's
// muscles pull against the effort (the antagonists' co-contraction and the passive elements
// outweighing the agonists), the pad is left and the export says 0 N. The thesis's objective, the
// mean squared torque error over the fit samples (`docs/reference/model.md`), compares the model's
// torque with that zero, so a model that predicts a torque against the effort there pays for it,
// the true one too.
//
// The fit MSE therefore has two parts: the samples the Kin-Com read above zero, where only the
// force noise separates the truth from the data ((sigma_F l)^2 on a simulated session), and the
// samples read as zero, where the truth's own torque against the effort counts in full. The split
// says how much of a fit's MSE, and of the truth's (the calibration bench's "noise floor"), comes
// from the zeros, and so whether a fit below that floor fits the noise or bends towards zeros the
// model cannot reach with its true parameters (measured: docs/results/calibration-speed.md).
#pragma once

#include <cstddef>
#include <vector>

#include "axo/ident/muscle/muscle_objective.hpp"

namespace axo::ident {

struct ZeroReadingSplit {
  std::size_t samples{};       ///< fit samples (the objective's)
  std::size_t zero_samples{};  ///< of them, the Kin-Com read 0 N
  double mse_Nm2{};            ///< the objective: squared error summed over all, / samples
  double zero_part_Nm2{};      ///< the zero readings' squared error summed, / samples (of mse)
  double read_mse_Nm2{};       ///< MSE over the samples read above zero alone (0 if none)
  double zero_fraction() const {
    return samples ? static_cast<double>(zero_samples) / static_cast<double>(samples) : 0.0;
  }
};

/// The split of the fit residuals at one valid x (throws std::invalid_argument, as
/// FastMuscleObjective::fit_residuals, for an invalid one).
ZeroReadingSplit split_at_zero_readings(const FastMuscleObjective& objective,
                                        const std::vector<double>& x);

}  // namespace axo::ident
