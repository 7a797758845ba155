#include "axo/ident/synth/excitation_signals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace axo::ident {

namespace {
template <class... A>
std::string fmt(const char* f, A... a) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}
}  // namespace

RandomSquarePulses::RandomSquarePulses(double offset_A, double amplitude_A, double min_width_s,
                                       double max_width_s, std::uint64_t seed, double centre_deg,
                                       double guard_deg)
    : level_A_(offset_A + amplitude_A),
      min_width_s_(min_width_s),
      max_width_s_(max_width_s),
      centre_deg_(centre_deg),
      guard_deg_(guard_deg),
      rng_(seed) {
  if (!(min_width_s > 0) || !(max_width_s >= min_width_s))
    throw std::invalid_argument("RandomSquarePulses: need 0 < min_width_s <= max_width_s");
  if (!(guard_deg > 0)) throw std::invalid_argument("RandomSquarePulses: guard_deg must be > 0");
}

double RandomSquarePulses::current_A(double t_s, double angle_deg) {
  while (t_s >= next_switch_s_) {
    next_switch_s_ = std::max(next_switch_s_, 0.0) + rng_.uniform(min_width_s_, max_width_s_);
    const double off = angle_deg - centre_deg_;
    sign_ = std::abs(off) > guard_deg_ ? (off > 0 ? -1.0 : 1.0) : -sign_;
  }
  return sign_ * level_A_;
}

std::string RandomSquarePulses::describe() const {
  return fmt("random square pulses +-%.3f A, widths %.2f..%.2f s", level_A_, min_width_s_,
             max_width_s_);
}

SineSweep::SineSweep(double offset_A, double amplitude_A, double f0_Hz, double f1_Hz,
                     double duration_s)
    : offset_A_(offset_A),
      amplitude_A_(amplitude_A),
      f0_Hz_(f0_Hz),
      f1_Hz_(f1_Hz),
      duration_s_(duration_s) {
  if (!(f0_Hz > 0) || !(f1_Hz > 0))
    throw std::invalid_argument("SineSweep: frequencies must be > 0");
  if (!(duration_s > 0)) throw std::invalid_argument("SineSweep: duration_s must be > 0");
}

double SineSweep::current_A(double t_s, double) {
  const double k = (f1_Hz_ - f0_Hz_) / duration_s_;
  const double phase = 2.0 * std::numbers::pi * (f0_Hz_ * t_s + 0.5 * k * t_s * t_s);
  const double s = std::sin(phase);
  if (s == 0.0) return 0.0;
  return std::copysign(offset_A_ + amplitude_A_ * std::abs(s), s);
}

std::string SineSweep::describe() const {
  return fmt("sine sweep +-(%.3f + %.3f abs(sin)) A, %.2f -> %.2f Hz", offset_A_, amplitude_A_,
             f0_Hz_, f1_Hz_);
}

TwoLevelWave::TwoLevelWave(Shape shape, double frequency_Hz, double low_A, double high_A, Trim trim)
    : shape_(shape), frequency_Hz_(frequency_Hz), low_A_(low_A), high_A_(high_A), trim_(trim) {
  if (!(frequency_Hz > 0)) throw std::invalid_argument("TwoLevelWave: frequency must be > 0");
  if (trim.gain_A_per_deg < 0 || trim.max_A < 0)
    throw std::invalid_argument("TwoLevelWave: trim gain and limit must be >= 0");
}

double TwoLevelWave::current_A(double t_s, double angle_deg) {
  const double shift =
      std::clamp(trim_.gain_A_per_deg * (trim_.centre_deg - angle_deg), -trim_.max_A, trim_.max_A);
  const double cycles = t_s * frequency_Hz_;
  if (shape_ == Shape::square)
    return shift + ((cycles - std::floor(cycles)) < 0.5 ? high_A_ : low_A_);
  const double mid = 0.5 * (high_A_ + low_A_), half = 0.5 * (high_A_ - low_A_);
  return shift + mid + half * std::sin(2.0 * std::numbers::pi * cycles);
}

std::string TwoLevelWave::describe() const {
  return fmt(
      shape_ == Shape::square
          ? "square wave %.2f Hz between %.3f and %.3f A, trim %.3f A/deg (max %.2f A) to %.0f deg"
          : "sinusoid %.2f Hz between %.3f and %.3f A, trim %.3f A/deg (max %.2f A) to %.0f deg",
      frequency_Hz_, low_A_, high_A_, trim_.gain_A_per_deg, trim_.max_A, trim_.centre_deg);
}

}  // namespace axo::ident
