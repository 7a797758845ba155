#include "axo/ident/synth/simulated_wearer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace axo::ident {

SimulatedWearer::SimulatedWearer(runtime::MuscleConfigPtr truth, std::uint64_t seed,
                                 WearerGains gains)
    : truth_(std::move(truth)),
      rng_(derive_seed(seed, "simulated-wearer")),
      gains_(gains),
      muscles_(truth_) {
  pending_.reserve(256);
}

double SimulatedWearer::advance(double t, const ArmState& s, double intent, double intent_rate) {
  const double e = intent - s.theta_rad[1];
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  const double u_unclamped =
      gains_.k_p * e + gains_.k_i * integral_ + gains_.k_d * (intent_rate - s.dtheta_rad_s[1]);
  drive_ = std::clamp(u_unclamped, -1.0, 1.0);
  if (drive_ == u_unclamped) integral_ += e * dt;  // a person does not wind up either
  // EMG packets due by t.
  while (next_packet_s_ <= t) {
    for (int band = 0; band < 2; ++band)
      for (int k = 0; k < 2; ++k) {
        arm::EmgRow row;
        row.band = band;
        row.time_s = next_packet_s_ + 2e-6 * k + 1e-4 * band;
        for (int p = 0; p < 8; ++p) {
          double d = gains_.background;
          for (const auto& m : truth_->muscles)
            if (m.band == band && m.pod == p + 1)
              d = std::max(d, models::is_flexor(m.spec.muscle) ? drive_ : -drive_);
          const double x = std::round(d * 120.0 * rng_.normal());
          row.pods[static_cast<std::size_t>(p)] = static_cast<int>(std::clamp(x, -128.0, 127.0));
        }
        pending_.push_back(row);
        muscles_.push_emg(row.band, row.time_s, row.pods);
      }
    next_packet_s_ += 0.020 + 0.010 * rng_.uniform();
  }
  // The muscles' torque on the 100 Hz grid, held between grid instants.
  while (next_grid_s_ <= t) {
    torque_ = muscles_.grid_step(next_grid_s_, s.theta_rad[1] * 180.0 / std::numbers::pi,
                                 s.theta_rad[0] * 180.0 / std::numbers::pi);
    next_grid_s_ += 0.01;
  }
  return torque_;
}

void SimulatedWearer::drain(const std::function<void(const arm::EmgRow&)>& sink) {
  for (const auto& r : pending_) sink(r);
  pending_.clear();
}

}  // namespace axo::ident
