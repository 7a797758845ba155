// The simulated ESCON logger board (axo-simulate board --pty): a pseudo-terminal that speaks the
// board's side of `docs/reference/formats.md#the-escon-logger-board-link` against the simulated arm
// (arm_plant.hpp), so axo-arm can be run end to end through its real serial path without the arm.
//
// Every 10 ms on its own CLOCK_MONOTONIC timer it advances the plant with the currents the last
// command encodes (arm_link_config.hpp: PWM below 25 is zero; the driver's current lag), and writes
// one measurement block per channel: the angle, the driver's 5 Hz averaged speed and the current,
// as 10-bit ADC counts with a little noise. Commands are read as they arrive and logged with their
// arrival time. Like the real board it has no watchdog: a command stays applied until the next.
//
// The arm is held at its initial posture (by the wearer or a stand) until the first command that
// asks for a non-zero current. Injected faults, each at a time after that first command: silence
// (no more blocks), garbage (lines that are no block), a dead channel (its blocks stop). Times in
// the command log are seconds since the first command.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "axo/arm/arm_link_config.hpp"
#include "axo/ident/sim/arm_plant.hpp"

namespace axo::ident {

struct EsconBoardOptions {
  models::ArmModel<double> truth;
  ArmState initial{};
  ArmPlantOptions plant{};
  arm::ArmLinkConfig wiring{};
  double period_s{0.010};
  double duration_s{0.0};   ///< 0: until stopped
  double noise_steps{0.3};  ///< std. dev. of the ADC noise before rounding [counts]
  std::uint64_t seed{1};
  double silence_at_s{-1}, garbage_at_s{-1}, dead_channel_at_s{-1};
  int dead_channel{0};      ///< 1 or 2 (with dead_channel_at_s)
  std::string command_log;  ///< "t_s,command,shoulder_A,elbow_A" per command received
  std::string state_log;  ///< "t_s,shoulder_rad,elbow_rad,shoulder_rad_s,elbow_rad_s,..." per tick
};

struct EsconBoardSummary {
  long commands{0}, bad_commands{0}, blocks{0};
  std::array<double, 2> max_abs_current_A{};  ///< per joint, over every command received
  std::array<double, 2> last_current_A{};     ///< what the last command asked for
  ArmState final_state{};
};

class EsconBoardEmulator {
 public:
  /// Opens the pseudo-terminal; throws std::runtime_error when the system has none to give.
  explicit EsconBoardEmulator(EsconBoardOptions options);
  ~EsconBoardEmulator();
  EsconBoardEmulator(const EsconBoardEmulator&) = delete;
  EsconBoardEmulator& operator=(const EsconBoardEmulator&) = delete;

  /// The device a client opens (/dev/pts/N).
  const std::string& device() const noexcept { return slave_path_; }
  /// Runs until `stop` turns true or the duration ends.
  EsconBoardSummary run(const std::atomic<bool>& stop);

 private:
  EsconBoardOptions o_;
  int master_{-1}, slave_keepalive_{-1};
  std::string slave_path_;
};

}  // namespace axo::ident
