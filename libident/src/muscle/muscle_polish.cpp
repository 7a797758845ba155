#include "axo/ident/muscle/muscle_polish.hpp"

namespace axo::ident {

MuscleUncertainty muscle_uncertainty(const FastMuscleObjective& objective,
                                     const MuscleModelSetup& setup, const std::vector<double>& x,
                                     int threads) {
  return least_squares_uncertainty(MuscleOptimizerAdaptor(objective, setup), x, threads);
}

PolishResult polish_muscle_fit(const FastMuscleObjective& objective, const MuscleModelSetup& setup,
                               const std::vector<double>& x0, const PolishSettings& settings) {
  return polish_least_squares(MuscleOptimizerAdaptor(objective, setup), x0, settings);
}

}  // namespace axo::ident
