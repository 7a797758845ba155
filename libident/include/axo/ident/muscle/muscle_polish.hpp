// Polishing a muscle calibration and measuring what its data identify: the Levenberg-Marquardt
// polish and the uncertainty analysis of optim/least_squares_polish.hpp on the muscle fit problem
// (muscle_optimizer_adaptor.hpp: the fit exercises' torque residuals, the delays held).
#pragma once

#include <vector>

#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"

namespace axo::ident {

using MuscleUncertainty = LeastSquaresUncertainty;

MuscleUncertainty muscle_uncertainty(const FastMuscleObjective& objective,
                                     const MuscleModelSetup& setup, const std::vector<double>& x,
                                     int threads = 1);

/// Throws std::invalid_argument when x0 is infeasible or of the wrong size.
PolishResult polish_muscle_fit(const FastMuscleObjective& objective, const MuscleModelSetup& setup,
                               const std::vector<double>& x0, const PolishSettings& settings);

}  // namespace axo::ident
