// The current commands of the identification experiments, as functions of time [A].
//
// Single joint (thesis Table 6.1, the authors' test plan notes170214.txt): random-period square
// pulses of alternating sign and sine sweeps with linearly changing frequency, both of magnitude
// offset + amplitude, where the offset (about the Coulomb level) makes the joint move at once.
// Two joints (thesis Table 7.1): constant-period square waves and sinusoids between two levels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "axo/ident/base/random_stream.hpp"

namespace axo::ident {

/// A command asked for at increasing times t >= 0 [s]. The joint's angle at that time is offered
/// so that a test can steer away from the end stops, as the experimenters did by choosing periods.
class ExcitationSignal {
 public:
  virtual ~ExcitationSignal() = default;
  virtual double current_A(double t_s, double angle_deg) = 0;
  virtual std::string describe() const = 0;
};

/// +-(offset + amplitude), widths uniform in [min_width, max_width]. The sign alternates, except
/// that a pulse never pushes further out once the joint is more than `guard_deg` from
/// `centre_deg` (set guard_deg to infinity for a purely open-loop sequence).
class RandomSquarePulses final : public ExcitationSignal {
 public:
  RandomSquarePulses(double offset_A, double amplitude_A, double min_width_s, double max_width_s,
                     std::uint64_t seed, double centre_deg, double guard_deg);
  double current_A(double t_s, double angle_deg) override;
  std::string describe() const override;

 private:
  double level_A_;
  double min_width_s_, max_width_s_;
  double centre_deg_, guard_deg_;
  RandomStream rng_;
  double next_switch_s_{-1.0};
  double sign_{-1.0};
};

/// sign(s) (offset + amplitude |s|), s = sin(phase), frequency linear from f0 to f1 over duration.
class SineSweep final : public ExcitationSignal {
 public:
  SineSweep(double offset_A, double amplitude_A, double f0_Hz, double f1_Hz, double duration_s);
  double current_A(double t_s, double angle_deg) override;
  std::string describe() const override;

 private:
  double offset_A_, amplitude_A_, f0_Hz_, f1_Hz_, duration_s_;
};

/// Slow steering of a wave toward a centre angle (see TwoLevelWave).
struct WaveTrim {
  double centre_deg{0.0};
  double gain_A_per_deg{0.0};
  double max_A{0.0};
};

/// Constant-period wave between low and high (square: high for the first half period).
///
/// With gravity, an open-loop wave drifts into an end stop; the experimenters tuned the asymmetry
/// of the levels by hand until it did not (thesis 7.1.1). `trim` does that tuning continuously:
/// both levels shift by gain x (centre - angle), limited to +-max, so the joint oscillates around
/// the centre. The logged command includes the shift. Gain 0 gives the plain wave.
class TwoLevelWave final : public ExcitationSignal {
 public:
  enum class Shape { square, sine };
  using Trim = WaveTrim;
  TwoLevelWave(Shape shape, double frequency_Hz, double low_A, double high_A, Trim trim = {});
  double current_A(double t_s, double angle_deg) override;
  std::string describe() const override;

 private:
  Shape shape_;
  double frequency_Hz_, low_A_, high_A_;
  Trim trim_;
};

}  // namespace axo::ident
