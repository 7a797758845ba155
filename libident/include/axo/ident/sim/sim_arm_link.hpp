// axo-arm's `--link sim`: the control loop closed in-process against the simulated arm
// (arm_plant.hpp), measured as the ESCON logger board would measure it (the same ADC counts and
// conversions, arm_link_config.hpp defaults) and paced by CLOCK_MONOTONIC absolute deadlines
// (clock_nanosleep) at the controller's 200 Hz, or as fast as it computes (`paced = false`, for
// tests and axo-controller-sim). Currents are clamped to the drivers' limits like the real link.
#pragma once

#include <time.h>

#include <array>
#include <functional>
#include <memory>

#include "axo/arm/arm_link.hpp"
#include "axo/ident/sim/arm_plant.hpp"

namespace axo::ident {

struct SimArmLinkOptions {
  double period_s{0.005};
  bool paced{true};
  /// The human torque at the elbow at plant time t [N m] (none by default).
  std::function<double(double t_s, const ArmState&)> human_torque;
};

class SimArmLink final : public arm::ArmLink {
 public:
  SimArmLink(std::unique_ptr<ArmPlant> plant, SimArmLinkOptions options = {});
  std::string describe() const override;
  double period_s() const override { return options_.period_s; }
  double velocity_filter_time_constant_s() const override {
    return models::driver_velocity_filter_time_constant_s();
  }
  Wait wait(arm::LinkSample& out, double timeout_s, std::string& error) override;
  arm::LinkEcho send(const arm::LinkCommand& c) override;
  bool send_zero() noexcept override;

  const ArmPlant& plant() const noexcept { return *plant_; }
  /// How late the loop woke after each deadline: the worst and the count over half a period.
  double worst_wake_latency_us() const noexcept { return worst_latency_us_; }

 private:
  std::unique_ptr<ArmPlant> plant_;
  SimArmLinkOptions options_;
  arm::ArmLinkConfig wiring_;
  std::array<double, 2> command_{};
  timespec next_{};
  bool started_{false};
  double worst_latency_us_{0};
};

}  // namespace axo::ident
