#include "axo/ident/sim/sim_arm_link.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/monotonic_deadline.hpp"
#include "axo/runtime/safety_limits.hpp"

namespace axo::ident {

SimArmLink::SimArmLink(std::unique_ptr<ArmPlant> plant, SimArmLinkOptions options)
    : plant_(std::move(plant)),
      options_(std::move(options)),
      wiring_(
          arm::arm_link_config_from_json(arm::default_arm_link_json(), "configs/arm-link.json")) {}

std::string SimArmLink::describe() const {
  return std::string("simulated arm (SUNDIALS plant, ") + (options_.paced ? "paced" : "unpaced") +
         " at " + std::to_string(static_cast<int>(std::lround(1.0 / options_.period_s))) + " Hz)";
}

arm::ArmLink::Wait SimArmLink::wait(arm::LinkSample& out, double, std::string& error) {
  if (options_.paced) {
    if (!started_) {
      ::clock_gettime(CLOCK_MONOTONIC, &next_);
      started_ = true;
    }
    arm::add_nanoseconds(next_, static_cast<long>(options_.period_s * 1e9));
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr);
    timespec now{};
    ::clock_gettime(CLOCK_MONOTONIC, &now);
    worst_latency_us_ = std::max(worst_latency_us_, arm::microseconds_between(now, next_));
  }
  try {
    const double human =
        options_.human_torque ? options_.human_torque(plant_->time_s(), plant_->state()) : 0.0;
    plant_->step(options_.period_s, command_, human);
  } catch (const std::exception& e) {
    error = std::string("simulated arm: ") + e.what();
    return Wait::failed;
  }
  const ArmState s = plant_->state();
  const auto w = plant_->averaged_motor_velocity_rad_s();
  const auto i = plant_->current_A();
  out.time_s = plant_->time_s();
  for (int j = 0; j < 2; ++j) {
    const double N = plant_->truth().joints[j].gear_ratio;
    const arm::EsconChannelCounts c =
        arm::encode_counts(wiring_.joint[j], 0, s.theta_rad[j], w[j], i[j]);
    out.joint[j] = arm::convert_counts(wiring_.joint[j], c, N);
    out.counts[j] = {c.angle, c.velocity, c.current};
  }
  return Wait::sample;
}

arm::LinkEcho SimArmLink::send(const arm::LinkCommand& c) {
  arm::LinkEcho e;
  command_ = runtime::clamp_to_driver_limits(c.current_A);
  for (int j = 0; j < 2; ++j) {
    if (!c.enable[j]) command_[j] = 0.0;  // a disabled driver makes no current
    e.on[j] = c.enable[j] ? 1 : 0;
  }
  e.current_A = command_;
  return e;
}

bool SimArmLink::send_zero() noexcept {
  command_ = {0.0, 0.0};
  return true;
}

}  // namespace axo::ident
