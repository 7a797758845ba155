#include "axo/ident/muscle/muscle_polish.hpp"

namespace axo::ident {

MuscleUncertainty muscle_uncertainty(const MuscleObjective& objective,
                                     const MuscleModelSetup& setup, const std::vector<double>& x,
                                     int threads) {
  return least_squares_uncertainty(MuscleFitProblem(objective, setup), x, threads);
}

PolishResult polish_muscle_fit(const MuscleObjective& objective, const MuscleModelSetup& setup,
                               const std::vector<double>& x0, const PolishSettings& settings) {
  return polish_least_squares(MuscleFitProblem(objective, setup), x0, settings);
}

}  // namespace axo::ident
