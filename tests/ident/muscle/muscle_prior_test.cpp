// The population prior (muscle_prior.hpp): per parameter the mean of the earlier wearers' values
// and their sample standard deviation, floored at 20 % and capped at 50 % of the bound range;
// refused without packs or when a pack lacks one of the model's muscles.
#include "axo/ident/muscle/muscle_prior.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/models/hill_parameter_table.hpp"

using namespace axo;
using namespace axo::ident;

TEST(MusclePrior, MeanAndFlooredSampleSpreadPerParameter) {
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const runtime::MuscleRuntimeConfig a = two_muscle_truth(bundled_wearer_truth());
  const runtime::MuscleRuntimeConfig b = two_muscle_truth(second_wearer_truth());
  const MusclePrior p = muscle_prior({a, b}, setup);
  const std::vector<double> xa = encode(a, setup), xb = encode(b, setup);
  const std::vector<double> lo = setup.vector_bounds(setup.lower),
                            hi = setup.vector_bounds(setup.upper);
  ASSERT_EQ(p.mean.size(), xa.size());
  for (std::size_t d = 0; d < xa.size(); ++d) {
    EXPECT_DOUBLE_EQ(p.mean[d], 0.5 * (xa[d] + xb[d])) << d;
    // Two values: the sample standard deviation is |a - b| / sqrt(2).
    const double sd = std::abs(xa[d] - xb[d]) / std::sqrt(2.0), range = hi[d] - lo[d];
    EXPECT_DOUBLE_EQ(p.spread[d], std::clamp(sd, 0.2 * range, 0.5 * range)) << d;
  }
  // One pack: its values, and the floor everywhere.
  const MusclePrior one = muscle_prior({a}, setup);
  for (std::size_t d = 0; d < xa.size(); ++d) {
    EXPECT_DOUBLE_EQ(one.mean[d], xa[d]);
    EXPECT_DOUBLE_EQ(one.spread[d], 0.2 * (hi[d] - lo[d]));
  }
}

TEST(MusclePrior, RefusesNoPacksAndPacksWithoutTheModelsMuscles) {
  const MuscleModelSetup four = thesis_muscle_model("4-muscle");
  EXPECT_THROW(muscle_prior({}, four), std::invalid_argument);
  // A 2-muscle configuration has no brachialis for the 4-muscle model.
  EXPECT_THROW(muscle_prior({two_muscle_truth(bundled_wearer_truth())}, four),
               std::invalid_argument);
}
