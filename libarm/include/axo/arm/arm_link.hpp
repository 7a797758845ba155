// What axo-arm's control loop talks to: the arm's I/O, one measurement in and one command out per
// tick. Three implementations: the lab's ESCON logger board (escon_link.hpp,
// `docs/reference/formats.md#the-escon-logger-board-link`), the thesis's real-time core
// (e3_link.hpp, docs/reference/formats.md#the-thesiss-real-time-core-link) and, in libident, the
// SUNDIALS arm plant in-process (sim_arm_link.hpp).
//
// The loop is timed by the link: wait() returns when the next measurement is there (the board
// answers each command with one sample; the real-time core answers each poll) or, for the
// simulation, at the next absolute deadline. Every link must be able to command zero current at
// any moment, whatever state it is in (send_zero: the board has no watchdog and keeps the last
// command applied; on the ESCON board it also disables both drivers).
#pragma once

#include <array>
#include <string>

#include "axo/arm/arm_link_config.hpp"
#include "axo/arm/arm_signals.hpp"
#include "axo/models/driver_velocity_filter.hpp"

namespace axo::arm {

struct LinkSample {
  double time_s{};                    ///< the link's own clock (board millis, plant time)
  std::array<JointReading, 2> joint;  ///< SI, joint side; index 0 shoulder
  /// Raw ADC counts per joint (angle, velocity, current), -1 where the link has none.
  std::array<std::array<int, 3>, 2> counts{{{-1, -1, -1}, {-1, -1, -1}}};
};

struct LinkCommand {
  /// Per joint: its driver enabled. A joint not enabled gets zero current and, where the link
  /// has an enable line (the ESCON board's on digits), its driver disabled.
  std::array<bool, 2> enable{};
  std::array<double, 2> current_A{};  ///< used by links that run the low level (escon, sim)
  std::array<double, 2> theta_ref_rad{}, dtheta_ref_rad_s{};  ///< used by the e3 link
};

/// What was put on the wire for each joint (PWM and direction; zero for links without them).
struct LinkEcho {
  std::array<int, 2> on{}, pwm{}, dir{};  ///< on: the enable digit sent (1 where a link has none)
  std::array<double, 2> current_A{};      ///< the current the encoded command asks for
};

class ArmLink {
 public:
  enum class Wait { sample, timeout, malformed, failed };

  virtual ~ArmLink() = default;
  virtual std::string describe() const = 0;
  /// The nominal period between measurements [s].
  virtual double period_s() const = 0;
  /// False when the low level runs elsewhere (the e3 core): then only references are sent.
  virtual bool runs_low_level() const { return true; }
  /// The time constant of the first-order filter the velocity reading went through [s]: the ESCON
  /// driver's 5 Hz "averaged speed" (driver_velocity_filter.hpp) for the board and the simulated
  /// arm, 0 where the velocity comes unfiltered (the e3 core reports its own).
  virtual double velocity_filter_time_constant_s() const { return 0.0; }
  /// Waits at most timeout_s for the next complete measurement. On `malformed` or `failed`,
  /// `error` says what (with the line number for malformed input).
  virtual Wait wait(LinkSample& out, double timeout_s, std::string& error) = 0;
  /// Sends one command; returns what went on the wire. Throws on a device error.
  virtual LinkEcho send(const LinkCommand& c) = 0;
  /// Commands zero current (or stops the drivers); never throws; true when it reached the device.
  virtual bool send_zero() noexcept = 0;
  /// What the link saw and skipped that a person should know of (the board's boot banner, text
  /// before its first measurement, a resent start command): one line per call, false when there
  /// is none. The loop logs each one.
  virtual bool take_note(std::string& /*out*/) { return false; }
  /// The device and the bytes that stop its drivers, for the signal handlers and the supervisor
  /// (which may only call write(2)); fd -1 for a link without a device (the simulation).
  virtual ZeroFrame zero_frame() const { return {}; }
};

}  // namespace axo::arm
