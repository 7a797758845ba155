// Wearers kept out of the calibration's design: simulated people the defaults were not
// tuned on, to show whether the calibration's speed and precision carry over. Each differs from
// the bundled and the second wearer in anthropometry (a body scale: muscle and tendon lengths
// times s, forces times s^2), in every Hill parameter (drawn, seeded, around the bundled wearer's
// and kept admissible), in the EMG's background noise and the Kin-Com force noise, and in the
// Kin-Com's speed. `axo-simulate session --wearer held-out-1` (to -14) records one (`--protocol
// thesis` for the thesis-protocol ones, as the bench runs them).
//
// Plausible: each wearer's simulated Kin-Com force (2- and 4-muscle, every exercise) stays below
// kPlausibleKinComForceN, an elbow torque of 110 N m at the 0.22 m lever, above what strong adults
// reach isokinetically; the recipes' test checks it. A draw found implausible after its run keeps
// its name and recipe (its runs are on record) and says why in `implausible`; the bench reports it
// apart, not as a target.
#pragma once

#include <string>
#include <vector>

#include "axo/ident/synth/synthetic_session.hpp"

namespace axo::ident {

struct HeldOutWearer {
  std::string name;                    ///< "held-out-1"
  runtime::MuscleRuntimeConfig truth;  ///< 4-muscle (two_muscle_truth gives the 2-muscle one)
  double body_scale{1.0};              ///< relative to the bundled wearer
  double speed_deg_s{60.0};            ///< of every Kin-Com exercise
  SessionNoise noise;
  std::string implausible;  ///< empty for a plausible wearer; otherwise why it is not a person
  /// The bench runs this wearer on the thesis's protocol (appendix B: 3 + 3 fit and 2 + 2
  /// validation exercises) at its speed, instead of the bench protocol (1 + 1 and 1 + 1).
  bool thesis_protocol{false};
};

/// The largest Kin-Com force a plausible held-out wearer's session reaches.
inline constexpr double kPlausibleKinComForceN = 500.0;

/// The held-out wearer of that name; throws std::invalid_argument naming the known ones
/// otherwise.
HeldOutWearer held_out_wearer(const std::string& name);

/// The names `held_out_wearer` knows ("held-out-1" to "held-out-14").
std::vector<std::string> held_out_wearer_names();

/// `exercises` at another Kin-Com speed (the same ranges and repetitions: a faster exercise is
/// shorter).
std::vector<SessionExerciseSpec> at_speed(std::vector<SessionExerciseSpec> exercises,
                                          double speed_deg_s);

}  // namespace axo::ident
