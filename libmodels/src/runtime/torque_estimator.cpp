#include "axo/runtime/torque_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace axo::runtime {

namespace {
std::vector<models::MuscleSpec> specs(const MuscleConfigPtr& c) {
  if (!c) throw std::invalid_argument("TorqueEstimator: config is null");
  std::vector<models::MuscleSpec> s;
  for (const auto& m : c->muscles) s.push_back(m.spec);
  return s;
}
}  // namespace

TorqueEstimator::TorqueEstimator(MuscleConfigPtr config)
    : cfg_(std::move(config)), model_(specs(cfg_), cfg_->geometry, 1.0 / cfg_->torque_rate_Hz) {
  for (std::size_t m = 0; m < cfg_->muscles.size(); ++m) envelope_[m].emplace(cfg_->emg_rate_Hz);
}

void TorqueEstimator::push_emg(int band, double t, const std::array<int, 8>& pods) noexcept {
  for (std::size_t m = 0; m < cfg_->muscles.size(); ++m)
    if (cfg_->muscles[m].band == band)
      psi_[m] = envelope_[m]->step(static_cast<double>(pods[cfg_->muscles[m].pod - 1]));
  last_emg_s_ = t;
}

double TorqueEstimator::grid_step(double t, double elbow_deg, double shoulder_deg) noexcept {
  // A non-finite angle (a broken sensor reading) must not enter the muscle state, where it would
  // stay forever: the last finite angles are held instead. Should the model's output still be
  // non-finite, its state is reset and the estimate is zero for that step.
  if (std::isfinite(elbow_deg)) last_elbow_deg_ = elbow_deg;
  if (std::isfinite(shoulder_deg)) last_shoulder_deg_ = shoulder_deg;
  raw_ = model_.step(psi_, last_elbow_deg_, last_shoulder_deg_);
  if (!std::isfinite(raw_)) {
    model_.reset();
    raw_ = 0.0;
  }
  if (!std::isfinite(t)) t = last_grid_s_ ? *last_grid_s_ : 0.0;
  const double dt = last_grid_s_ ? std::max(0.0, t - *last_grid_s_) : 0.0;
  last_grid_s_ = t;
  stale_ = !last_emg_s_ || t - *last_emg_s_ > kEmgStaleAfter_s;
  scale_ = std::clamp(scale_ + (stale_ ? -dt : dt) / kEmgRamp_s, 0.0, 1.0);
  return scale_ * raw_;
}

}  // namespace axo::runtime
