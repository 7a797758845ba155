#include "axo/runtime/computed_torque_controller.hpp"

#include <cmath>
#include <stdexcept>

#include "axo/models/arm_dynamics.hpp"
#include "axo/runtime/safety_limits.hpp"

namespace axo::runtime {

namespace {
/// Beyond the range of motion by more than this, a reading is a sensor fault, not a pose.
constexpr double kSensorMargin_rad = 15.0 * kDeg;
}  // namespace

ComputedTorqueController::ComputedTorqueController(ConfigPtr config, double tick_s, PidGains gains)
    : active_(std::move(config)), tick_s_(tick_s), gains_(gains) {
  if (!active_) throw std::invalid_argument("ComputedTorqueController: config is null");
  if (!(tick_s > 0) || !std::isfinite(tick_s))
    throw std::invalid_argument("ComputedTorqueController: tick_s must be positive and finite");
  if (gains.k_p < 0 || gains.k_v < 0 || gains.k_i < 0 || !(gains.integral_limit_rad_s >= 0) ||
      !(gains.torque_gain >= 0))
    throw std::invalid_argument("ComputedTorqueController: gains must be non-negative");
  if (!(gains.current_lead_s >= 0 && gains.current_lead_s <= 0.5))
    throw std::invalid_argument(
        "ComputedTorqueController: current_lead_s must be within [0, 0.5] s");
  if (!(gains.admittance_gain > 0) || !(gains.admittance_pole_rad_s > 0))
    throw std::invalid_argument(
        "ComputedTorqueController: admittance gain and pole must be positive");
  admittance_a_ = std::exp(-gains.admittance_pole_rad_s * tick_s);
  admittance_b_ = gains.admittance_gain / gains.admittance_pole_rad_s * (1.0 - admittance_a_);
}

void ComputedTorqueController::request_config(ConfigPtr next) {
  if (!next) throw std::invalid_argument("ComputedTorqueController::request_config: null config");
  ConfigPtr old;
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    old = std::move(retired_);  // freed here, outside the real-time path
    pending_ = std::move(next);
  }
}

void ComputedTorqueController::take_pending_config() noexcept {
  // Swap in a pending configuration between ticks; never wait for the lock.
  if (!pending_mutex_.try_lock()) return;
  if (pending_) {
    retired_ = std::move(active_);
    active_ = std::move(pending_);
    pending_.reset();
  }
  pending_mutex_.unlock();
}

void ComputedTorqueController::latch_faults(const ControllerInput& in) noexcept {
  // A bad reading latches a fault until an explicit reset with good readings.
  Fault now = Fault::none;
  for (int j = 0; j < 2; ++j) {
    const double th = in.theta_rad[j], w = in.dtheta_rad_s[j];
    if (!std::isfinite(th) || !std::isfinite(w) || !std::isfinite(in.theta_ref_rad[j]) ||
        !std::isfinite(in.dtheta_ref_rad_s[j]) || !std::isfinite(in.ddtheta_ref_rad_s2[j]) ||
        !std::isfinite(in.human_torque_Nm)) {
      now = Fault::non_finite_sensor;
    } else if (th < kSafetyLimits[j].min_angle_rad - kSensorMargin_rad ||
               th > kSafetyLimits[j].max_angle_rad + kSensorMargin_rad ||
               std::abs(w) > kMaxJointSpeed_rad_s) {
      if (now == Fault::none) now = Fault::sensor_out_of_range;
    }
  }
  if (now != Fault::none)
    fault_ = now;
  else if (in.reset_fault)
    fault_ = Fault::none;
}

ComputedTorqueController::References ComputedTorqueController::references(
    const ControllerInput& in) noexcept {
  // The elbow's from the admittance in that mode.
  References r{in.theta_ref_rad, in.dtheta_ref_rad_s, in.ddtheta_ref_rad_s2};
  if (in.mode == ControlMode::admittance) {
    admittance_velocity_ =
        admittance_a_ * admittance_velocity_ + admittance_b_ * in.human_torque_Nm;
    r.dtheta[1] = admittance_velocity_;
    r.theta[1] = in.theta_rad[1] + tick_s_ * admittance_velocity_;
    r.ddtheta[1] = gains_.admittance_pole_rad_s *
                   (gains_.admittance_gain / gains_.admittance_pole_rad_s * in.human_torque_Nm -
                    admittance_velocity_);
  }
  return r;
}

double ComputedTorqueController::limited_current(int j, double i, double e,
                                                 const ControllerInput& in,
                                                 bool& saturated) noexcept {
  const auto& m = active_->model.joints[j];
  const double limit = max_current_command_A(j, m.torque_constant_Nm_per_A, m.gear_ratio);
  saturated = false;
  if (std::abs(i) > limit) {
    i = std::copysign(limit, i);
    saturated = true;
  }
  // Range of motion: never push further out of it.
  if ((in.theta_rad[j] >= kSafetyLimits[j].max_angle_rad && i > 0) ||
      (in.theta_rad[j] <= kSafetyLimits[j].min_angle_rad && i < 0)) {
    i = 0.0;
    saturated = true;
  }
  // Anti-windup: integrate only while the output is not saturated, within a bound. In the
  // admittance and torque modes the elbow integrator is off: the admittance re-anchors its
  // reference to the measurement every tick, so int(e) would only accumulate the lead
  // T_c dtheta_d and wind up (with it on: 14 % velocity overshoot after 2 s in the test).
  const bool integrate = !(j == 1 && in.mode != ControlMode::position);
  if (!saturated && integrate) {
    integral_[j] += e * tick_s_;
    const double L = gains_.integral_limit_rad_s;
    integral_[j] = integral_[j] > L ? L : (integral_[j] < -L ? -L : integral_[j]);
  }
  return i;
}

ControllerOutput ComputedTorqueController::tick(const ControllerInput& in) noexcept {
  take_pending_config();
  ControllerOutput out;
  latch_faults(in);
  out.fault = fault_;
  const bool run = in.enable && !in.emergency_stop && fault_ == Fault::none;
  out.emergency_stopped = in.emergency_stop;
  if (!run) {
    integral_ = {0.0, 0.0};
    admittance_velocity_ = 0.0;
    was_enabled_ = false;
    return out;  // drivers disabled, zero current
  }
  if (!was_enabled_) {  // reset on enable
    integral_ = {0.0, 0.0};
    have_feed_forward_ = false;
    admittance_velocity_ = 0.0;
  }
  was_enabled_ = true;
  const References r = references(in);
  const bool torque_mode = in.mode == ControlMode::torque;

  const models::ArmModel<double>& model = active_->model;
  using V = models::Vec2<double>;
  const V q(in.theta_rad[0], in.theta_rad[1]), dq(in.dtheta_rad_s[0], in.dtheta_rad_s[1]);
  V y;
  std::array<double, 2> e{}, de{};
  for (int j = 0; j < 2; ++j) {
    e[j] = r.theta[j] - in.theta_rad[j];
    de[j] = r.dtheta[j] - in.dtheta_rad_s[j];
    y(j) = gains_.k_i * integral_[j] + gains_.k_p * e[j] + gains_.k_v * de[j] + r.ddtheta[j];
  }
  if (torque_mode) {
    y(1) = 0.0;  // no elbow position loop
    e[1] = 0.0;
  }
  V tau = models::arm_inertia_matrix(model, q) * y + models::arm_bias_Nm(model, q, dq);
  if (torque_mode) tau(1) += gains_.torque_gain * in.human_torque_Nm;
  // The lead's input: the feed-forward along the reference (position mode only).
  const bool lead = gains_.current_lead_s > 0 && in.mode == ControlMode::position;
  V ff = V::Zero();
  if (lead) {
    const V qr(r.theta[0], r.theta[1]), dqr(r.dtheta[0], r.dtheta[1]),
        ddqr(r.ddtheta[0], r.ddtheta[1]);
    ff = models::arm_inertia_matrix(model, qr) * ddqr + models::arm_bias_Nm(model, qr, dqr);
  }
  for (int j = 0; j < 2; ++j) {
    const auto& m = model.joints[j];
    double i = tau(j) / (m.gear_ratio * m.torque_constant_Nm_per_A);
    if (lead) {
      const double i_ff = ff(j) / (m.gear_ratio * m.torque_constant_Nm_per_A);
      if (have_feed_forward_)
        i += gains_.current_lead_s * (i_ff - previous_feed_forward_A_[j]) / tick_s_;
      previous_feed_forward_A_[j] = i_ff;
    }
    bool saturated = false;
    out.current_A[j] = limited_current(j, i, e[j], in, saturated);
    out.saturated[j] = saturated;
    out.driver_enabled[j] = true;
  }
  have_feed_forward_ = lead;
  return out;
}

}  // namespace axo::runtime
