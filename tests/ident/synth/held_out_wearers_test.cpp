// The held-out wearers (synth/held_out_wearers.hpp): what their header and the docs promise of
// them (Kin-Com speeds and noise of the recipes, admissible Hill parameters inside the bounds,
// other than the bundled wearer's), the same for every call, and an unknown name refused; and
// plausible: the Kin-Com force of their simulated sessions, read back by the Kin-Com reader, below
// the header's bound, except for the one wearer marked implausible, which does exceed it.
#include "axo/ident/synth/held_out_wearers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

TEST(HeldOutWearers, EachIsAdmissibleOtherThanTheBundledWearerAndRepeats) {
  const std::vector<std::string> names = held_out_wearer_names();
  ASSERT_EQ(names, (std::vector<std::string>{"held-out-1", "held-out-2", "held-out-3", "held-out-4",
                                             "held-out-5", "held-out-6", "held-out-7", "held-out-8",
                                             "held-out-9", "held-out-10", "held-out-11",
                                             "held-out-12", "held-out-13", "held-out-14"}));
  // The recipes as docs/results/calibration-speed.md states them.
  const double speed[] = {45.0, 90.0, 120.0, 75.0,  60.0, 50.0, 105.0,
                          40.0, 80.0, 55.0,  100.0, 70.0, 65.0, 85.0},
               scale[] = {0.88, 1.12, 0.94, 1.06, 0.84, 1.16, 0.91,
                          1.09, 0.97, 1.03, 0.80, 1.20, 0.92, 1.08},
               background[] = {0.05,  0.02, 0.035, 0.045, 0.04, 0.025, 0.03,
                               0.055, 0.06, 0.015, 0.07,  0.01, 0.045, 0.025},
               force[] = {0.8,  0.3,  0.6,  1.0,  0.7, 0.9, 0.45,
                          0.55, 0.35, 0.75, 0.25, 1.2, 0.6, 0.9};
  const runtime::MuscleRuntimeConfig bundled = bundled_wearer_truth();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const HeldOutWearer w = held_out_wearer(names[k]);
    EXPECT_EQ(w.name, names[k]);
    EXPECT_EQ(w.speed_deg_s, speed[k]);
    EXPECT_EQ(w.body_scale, scale[k]);
    EXPECT_EQ(w.noise.emg_background, background[k]);
    EXPECT_EQ(w.noise.force_noise_N, force[k]);
    EXPECT_EQ(!w.implausible.empty(), names[k] == "held-out-10") << names[k];
    EXPECT_EQ(w.thesis_protocol, k >= 12) << names[k];
    ASSERT_EQ(w.truth.muscles.size(), bundled.muscles.size());
    for (std::size_t m = 0; m < w.truth.muscles.size(); ++m) {
      double block[models::kHillParameterCount], base[models::kHillParameterCount];
      models::write_hill_parameters(w.truth.muscles[m].spec.hill, block);
      models::write_hill_parameters(bundled.muscles[m].spec.hill, base);
      EXPECT_EQ(muscle_constraint_violation(block), 0.0) << names[k] << " muscle " << m;
      for (std::size_t p = 0; p < models::kHillParameterCount; ++p) {
        const char* what = models::kHillParameterTable[p].name;
        EXPECT_GT(block[p], models::kHillParameterTable[p].lower) << names[k] << " " << what;
        EXPECT_LT(block[p], models::kHillParameterTable[p].upper) << names[k] << " " << what;
        EXPECT_NE(block[p], base[p]) << names[k] << " muscle " << m << " " << what;
      }
    }
    const HeldOutWearer again = held_out_wearer(names[k]);
    for (std::size_t m = 0; m < w.truth.muscles.size(); ++m)
      EXPECT_EQ(again.truth.muscles[m].spec.hill.F_CEmax_N, w.truth.muscles[m].spec.hill.F_CEmax_N);
  }
  try {
    held_out_wearer("held-out-15");
    ADD_FAILURE() << "an unknown held-out wearer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "held_out_wearer: 'held-out-15' is not one of held-out-1, held-out-2, held-out-3, "
                 "held-out-4, held-out-5, held-out-6, held-out-7, held-out-8, held-out-9, "
                 "held-out-10, held-out-11, held-out-12, held-out-13, held-out-14");
  }
  // A faster Kin-Com: the same exercises, every one at the new speed.
  const auto fast = at_speed(bundled_wearer_exercises(), 90.0);
  ASSERT_EQ(fast.size(), bundled_wearer_exercises().size());
  for (const auto& e : fast) EXPECT_EQ(e.speed_deg_s, 90.0);
}

TEST(HeldOutWearers, EachSessionsKinComForceIsAPersonsUnlessMarkedImplausible) {
  // Each wearer's session as the bench runs it (its protocol, speed and noise; 4-muscle and its
  // 2-muscle truth), written
  // and read back by the Kin-Com reader: the largest |force| below kPlausibleKinComForceN (an
  // implausible draw, like a 5000 N one replaced before it was ever run, is caught before any run);
  // the wearer marked implausible does exceed it, so the mark says what the data show. The
  // bundled wearer, for scale, stays well below.
  const auto peak_force = [](const runtime::MuscleRuntimeConfig& truth, const HeldOutWearer* w) {
    const auto protocol =
        w && w->thesis_protocol ? thesis_protocol_exercises() : bundled_wearer_exercises();
    const auto exercises = w ? at_speed(protocol, w->speed_deg_s) : protocol;
    const SyntheticSession s = simulate_session(truth, exercises, 1, "S-PLAUSIBLE", true,
                                                std::nullopt, w ? w->noise : SessionNoise{});
    const axo::test::TempDir dir("held-out");
    double peak = 0;
    int exports = 0;
    for (const auto& [name, text] : s.files) {
      if (text.rfind(kKinComFirstLine, 0) != 0) continue;
      const KinComExport e = read_kincom_export(dir.write(name, text));
      for (double f : e.force_N) peak = std::max(peak, std::abs(f));
      ++exports;
    }
    EXPECT_EQ(exports, w && w->thesis_protocol ? 10 : 4);
    return peak;
  };
  const double bundled = peak_force(bundled_wearer_truth(), nullptr);
  EXPECT_GT(bundled, 100.0);
  EXPECT_LT(bundled, 0.5 * kPlausibleKinComForceN);
  for (const std::string& name : held_out_wearer_names()) {
    const HeldOutWearer w = held_out_wearer(name);
    const double peak =
        std::max(peak_force(w.truth, &w), peak_force(two_muscle_truth(w.truth), &w));
    if (w.implausible.empty())
      EXPECT_LT(peak, kPlausibleKinComForceN) << name;
    else
      EXPECT_GT(peak, kPlausibleKinComForceN) << name << ": " << w.implausible;
  }
}
