// A population prior for the muscle calibration: labs calibrate wearer after wearer, so
// a new wearer's search may start where earlier wearers ended. From earlier wearers' muscle packs
// (or their configurations), per calibration parameter of the setup's muscles: the mean over the
// packs and a spread, the sample standard deviation, floored at 20 % of the parameter's bound
// range and capped at half of it: a few packs understate how much wearers differ, and a search
// held too close to their mean stays in its basin (measured: with a 5 % floor the prior made two
// of four bench wearers end further from the floor; with 20 % none, and it reached the floor
// sooner or as soon on all four, docs/results/calibration-speed.md).
//
// The default calibration's CMA-ES then starts its first run at the prior's mean with the spreads
// as its steps per coordinate (restarts draw at random as without a prior); the objective is not
// changed (no regularisation towards the prior), so the result can only be pulled towards the
// prior by where the search starts, never away from the data's own optimum.
//
// Body size: the model's geometry (the Pigeon moment arms and length changes,
// `docs/reference/model.md#the-hill-muscle`) does not scale with the wearer, and packs record no
// anthropometry, so the lengths and forces are averaged as they are; the spread carries the
// population's differences in size.
#pragma once

#include <string>
#include <vector>

#include "axo/ident/muscle/muscle_calibration.hpp"

namespace axo::ident {

struct MusclePrior {
  std::vector<double> mean;    ///< per calibration parameter (setup's order), in its unit
  std::vector<double> spread;  ///< the same
};

/// The prior of configurations, each holding the setup's muscles (throws std::invalid_argument
/// naming the missing muscle otherwise, or when `configs` is empty).
MusclePrior muscle_prior(const std::vector<runtime::MuscleRuntimeConfig>& configs,
                         const MuscleModelSetup& setup);

/// The prior of muscle packs read from `paths` (refused as the runtime refuses a pack; a pack
/// without one of the setup's muscles refused naming the file).
MusclePrior muscle_prior_from_packs(const std::vector<std::string>& paths,
                                    const MuscleModelSetup& setup);

}  // namespace axo::ident
