#include "axo/ident/synth/held_out_wearers.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/muscle/muscle_calibration.hpp"
#include "axo/models/hill_parameter_table.hpp"

namespace axo::ident {

namespace {

struct Recipe {
  double body_scale, speed_deg_s, emg_background, force_noise_N;
  std::uint64_t seed;
  const char* implausible{nullptr};  ///< why the draw is not a person; kept as it was run
  bool thesis_protocol{false};       ///< the bench runs it on the thesis's protocol
};

constexpr Recipe kRecipes[] = {
    {0.88, 45.0, 0.05, 0.8, 0x48454c44'4f555431ull},  // smaller, slower exercises, noisier
    {1.12, 90.0, 0.02, 0.3, 0x48454c44'4f555432ull},  // larger, faster exercises, quieter
    // Added before the search's second design, and not run until that
    // design was fixed: a little smaller and much faster; a little larger, noisier force.
    {0.94, 120.0, 0.035, 0.6, 0x48454c44'4f555443ull},  // (seed ...33 left xi at the bundled 0.99)
    {1.06, 75.0, 0.045, 1.0, 0x48454c44'4f555444ull},   // (...34 drew forces over 5000 N)
    // Added before the third design, and not run until that design was fixed:
    // the smallest wearer at the thesis's speed; the largest, slow, with a quiet band. (Four
    // earlier seed pairs, ...45/46 to ...75/76, left xi of the third muscle at the bundled 0.99, as
    // the clamp at 98 % of its range does half the time; replaced before any session was
    // simulated.)
    {0.84, 60.0, 0.04, 0.7, 0x48454c44'4f555480ull},
    {1.16, 50.0, 0.025, 0.9, 0x48454c44'4f555481ull},
    // Added before the 2-muscle design, and not run until that design was
    // fixed: a little small, fast, with a quiet force; a little large, the slowest, noisy EMG.
    // (Seeds ...90, ...92 and ...94 left xi of the third muscle at the bundled 0.99; replaced
    // before any session was simulated.)
    {0.91, 105.0, 0.03, 0.45, 0x48454c44'4f555496ull},
    {1.09, 40.0, 0.055, 0.55, 0x48454c44'4f555491ull},
    // Added before the cheaper polish, and not run until the change
    // was fixed: nearly the bundled size with the noisiest EMG and a quiet force, fast; a little
    // large with the quietest EMG, slow. (The seed pairs ...a0/a1 to ...a4/a5 each left xi of the
    // third muscle at the bundled 0.99; replaced before any session was simulated.)
    {0.97, 80.0, 0.06, 0.35, 0x48454c44'4f5554a6ull},
    // Found after its blind run: the draw's Kin-Com force reaches 1600 N in extension.
    {1.03, 55.0, 0.015, 0.75, 0x48454c44'4f5554a7ull,
     "its simulated Kin-Com force reaches 1600 N in extension (350 N m at the 0.22 m lever, "
     "beyond any person), so the fit's floor is not the noise's"},
    // Added with the plausibility check (the Kin-Com force below
    // kPlausibleKinComForceN) in the test, before any run: the smallest wearer, fast, with the
    // noisiest EMG and the quietest force; the largest, with the quietest EMG and the noisiest
    // force. (Seeds ...b0/b1 to ...b6/b7 left xi of the third muscle at the bundled 0.99, and
    // ...b6 drew a Kin-Com force over the bound; replaced before any session was calibrated.)
    {0.80, 100.0, 0.07, 0.25, 0x48454c44'4f5554b8ull},
    {1.20, 70.0, 0.01, 1.2, 0x48454c44'4f5554b9ull},
    // Added before the recombination of the screened candidates was tried, and
    // not run until the design was fixed: the first held-out wearers on the thesis's protocol
    // (3 + 3 fit exercises), since every design change from the third design on aimed at the
    // bundled wearer's thesis-protocol session. A little small, medium EMG and force noise; a
    // little large and faster, quiet EMG. (Seeds ...c0 and ...c2/c3 left xi of the third muscle at
    // the bundled 0.99, and ...c0/c1 drew a Kin-Com force over 5000 N; replaced before any session
    // was calibrated.)
    {0.92, 65.0, 0.045, 0.6, 0x48454c44'4f5554c4ull, nullptr, true},
    {1.08, 85.0, 0.025, 0.9, 0x48454c44'4f5554c5ull, nullptr, true},
};

/// One muscle's parameters drawn around `base`: the poles moved by N(0, 0.15), the delay by
/// N(0, 0.015) s, every other parameter times exp(N(0, 0.25)); lengths then times s and the force
/// times s^2; all inside 2-98 % of the calibration bounds, redrawn until admissible.
models::HillParameters draw(const models::HillParameters& base, double s, RandomStream& rng) {
  using models::HillParameter;
  double block[models::kHillParameterCount];
  for (;;) {
    models::write_hill_parameters(base, block);
    for (std::size_t k = 0; k < models::kHillParameterCount; ++k) {
      const auto id = static_cast<HillParameter>(k);
      const double lo = models::kHillParameterTable[k].lower,
                   hi = models::kHillParameterTable[k].upper;
      double v = block[k];
      if (id == HillParameter::C1 || id == HillParameter::C2)
        v += 0.15 * rng.normal();
      else if (id == HillParameter::d)
        v += 0.015 * rng.normal();
      else
        v *= std::exp(0.25 * rng.normal());
      if (id == HillParameter::L_max || id == HillParameter::L_CE0 || id == HillParameter::L_ts)
        v *= s;
      if (id == HillParameter::F_CEmax) v *= s * s;
      block[k] = std::clamp(v, lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo));
    }
    if (muscle_constraint_violation(block) == 0) return models::hill_parameters_from(block);
  }
}

}  // namespace

HeldOutWearer held_out_wearer(const std::string& name) {
  const std::vector<std::string> names = held_out_wearer_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("held_out_wearer: '" + name + "' is not one of " + known);
  }
  const Recipe& r = kRecipes[it - names.begin()];
  HeldOutWearer w;
  w.name = name;
  w.body_scale = r.body_scale;
  w.speed_deg_s = r.speed_deg_s;
  w.noise = {r.emg_background, r.force_noise_N};
  if (r.implausible) w.implausible = r.implausible;
  w.thesis_protocol = r.thesis_protocol;
  w.truth = bundled_wearer_truth();
  RandomStream rng(r.seed);
  for (auto& m : w.truth.muscles) m.spec.hill = draw(m.spec.hill, r.body_scale, rng);
  return w;
}

std::vector<std::string> held_out_wearer_names() {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < std::size(kRecipes); ++k)
    names.push_back("held-out-" + std::to_string(k + 1));
  return names;
}

std::vector<SessionExerciseSpec> at_speed(std::vector<SessionExerciseSpec> exercises,
                                          double speed_deg_s) {
  for (auto& e : exercises) e.speed_deg_s = speed_deg_s;
  return exercises;
}

}  // namespace axo::ident
