// ArmLink over the ESCON logger board (`docs/reference/formats.md#the-escon-logger-board-link`):
// measurement blocks in, commands out, through a serial device in raw mode and the wiring of
// arm_link_config.hpp (which also names the firmware generation, and so the command's form).
//
// The late-2016 firmware sends nothing until it is commanded, and then one sample per command. So
// the loop sends the disabling command (both drivers off, PWM 0) as soon as the port is open, and
// the link sends it again when the board's boot banner arrives (opening the port reset the board:
// what was sent during its boot is lost) and every kRestartInterval_s until the first sample;
// text before the first sample is skipped and handed to the loop as a note. From then on the loop
// answers each sample with one command. Every current is clamped to the drivers' limits
// (safety_limits.hpp) before it is encoded, whatever the controller asked, and encoded rounding
// toward zero.
#pragma once

#include <array>
#include <chrono>
#include <deque>
#include <memory>
#include <string>

#include "axo/arm/arm_link.hpp"
#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/serial_port.hpp"

namespace axo::arm {

class EsconLink final : public ArmLink {
 public:
  /// Opens the device (throws SerialError); `gear_ratio` per joint converts the motor-side
  /// velocity to the joint side. The first send_zero() starts the board.
  EsconLink(const SerialSpec& spec, ArmLinkConfig config, std::array<double, 2> gear_ratio);
  std::string describe() const override;
  double period_s() const override { return 0.010; }
  double velocity_filter_time_constant_s() const override {
    return models::driver_velocity_filter_time_constant_s();
  }
  Wait wait(LinkSample& out, double timeout_s, std::string& error) override;
  LinkEcho send(const LinkCommand& c) override;
  bool send_zero() noexcept override;
  bool take_note(std::string& out) override;
  ZeroFrame zero_frame() const override {
    return ZeroFrame::of(port_.fd(), encode_escon_command(kEsconDisable, config_.firmware));
  }

  /// Until the first sample, the disabling command is sent again this often [s] (a command lost
  /// in the board's boot is not waited for forever). Default 0.5 s.
  static constexpr double kRestartInterval_s = 0.5;

 private:
  using clock = std::chrono::steady_clock;
  void send_start_command(const char* why);
  SerialSpec spec_;
  ArmLinkConfig config_;
  std::array<double, 2> gear_;
  SerialPort port_;
  EsconStreamParser parser_;
  std::array<char, 512> buf_{};
  std::size_t buf_pos_{0}, buf_len_{0};
  clock::time_point last_start_command_{};
  std::deque<std::string> notes_;
};

}  // namespace axo::arm
