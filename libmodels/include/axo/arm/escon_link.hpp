// ArmLink over the ESCON logger board (`docs/reference/formats.md#the-escon-logger-board-link`):
// measurement blocks in, `$dppp dppp` commands out, through a serial device in raw mode and the
// wiring of arm_link_config.hpp. Every current is clamped to the drivers' limits
// (safety_limits.hpp) before it is encoded, whatever the controller asked; a zero command is PWM 0
// on both channels.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "axo/arm/arm_link.hpp"
#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/serial_port.hpp"

namespace axo::arm {

class EsconLink final : public ArmLink {
 public:
  /// Opens the device (throws SerialError); `gear_ratio` per joint converts the motor-side
  /// velocity to the joint side.
  EsconLink(const SerialSpec& spec, ArmLinkConfig config, std::array<double, 2> gear_ratio);
  std::string describe() const override;
  double period_s() const override { return 0.010; }
  double velocity_filter_time_constant_s() const override {
    return models::driver_velocity_filter_time_constant_s();
  }
  Wait wait(LinkSample& out, double timeout_s, std::string& error) override;
  LinkEcho send(const LinkCommand& c) override;
  bool send_zero() noexcept override;

 private:
  SerialSpec spec_;
  ArmLinkConfig config_;
  std::array<double, 2> gear_;
  SerialPort port_;
  EsconStreamParser parser_;
  std::array<char, 512> buf_{};
  std::size_t buf_pos_{0}, buf_len_{0};
};

}  // namespace axo::arm
