// The simulated ESCON logger board (axo-simulate board --pty): a pseudo-terminal that speaks the
// board's side of `docs/reference/formats.md#the-escon-logger-board-link` against the simulated arm
// (arm_plant.hpp), so axo-arm can be run end to end through its real serial path without the arm.
//
// By default it behaves like the firmware the lab ran (pacing `answer`):
// - a reset at start and whenever a client flushes the port on opening it (as the host's DTR
//   resets an Arduino-class board when it opens the port): the drivers go disabled, the board
//   boots for `boot_s` (what arrives meanwhile is lost, as in a bootloader), then prints
//   "Scheduler running" and waits;
// - no measurement before the first command; then two 10 ms tasks: the command task takes one
//   command per period from a 64-byte receive buffer and, when none is complete, waits for it
//   with nothing else running (no measurement meanwhile); the measuring task sends one sample per
//   period, 5 ms before the command task; a task that fell behind runs at once, at most once more
//   (two samples may come back to back);
// - commands read as the firmware reads them ('$' and the generation's digits through atoi, no
//   check: parse_command_as_firmware), the enable digits applied to the drivers (a disabled driver
//   makes no current whatever its PWM). No watchdog: a command stays applied until the next.
// Pacing `timer` is the idealised board kept for comparison: a sample every 10 ms on its own clock
// from the start, no banner, commands (strictly decoded) applied as they arrive.
//
// The arm itself moves on its own 10 ms clock, whatever the tasks do: it advances the plant with
// the currents the applied command encodes (arm_link_config.hpp; the drivers' current lag), held at
// its initial posture (by the wearer or a stand) until the first command that asks for a non-zero
// current. Measurements are the angle, the driver's 5 Hz averaged speed and the current as 10-bit
// ADC counts with a little noise. Injected faults, each at a time after the first applied command:
// silence (no more measurements; commands are still read and applied), garbage (lines that are no
// block), a dead channel (its blocks stop). Times in the command log are seconds since the first
// applied command (negative before it).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "axo/arm/arm_link_config.hpp"
#include "axo/ident/sim/arm_plant.hpp"

namespace axo::ident {

enum class BoardPacing {
  answer,  ///< the lab's firmware: measures only once commanded, one sample per command
  timer,   ///< the idealised board: a sample every period from the start, whatever is sent
};

struct EsconBoardOptions {
  models::ArmModel<double> truth;
  ArmState initial{};
  ArmPlantOptions plant{};
  arm::ArmLinkConfig wiring{};  ///< also names the firmware, and so the commands' form
  BoardPacing pacing{BoardPacing::answer};
  double boot_s{1.0};  ///< from a reset to the banner [s] (pacing answer)
  double period_s{0.010};
  double duration_s{0.0};   ///< 0: until stopped
  double noise_steps{0.3};  ///< std. dev. of the ADC noise before rounding [counts]
  std::uint64_t seed{1};
  double silence_at_s{-1}, garbage_at_s{-1}, dead_channel_at_s{-1};
  int dead_channel{0};  ///< 1 or 2 (with dead_channel_at_s)
  /// "t_s,command,shoulder_A,elbow_A,shoulder_on,elbow_on,applied,monotonic_s" per command
  /// received (applied 0: lost while the board booted or for want of room in its buffer;
  /// monotonic_s: the arrival on CLOCK_MONOTONIC, the clock other processes can compare with).
  std::string command_log;
  std::string state_log;  ///< "t_s,shoulder_rad,elbow_rad,shoulder_rad_s,elbow_rad_s,..." per tick
};

struct EsconBoardSummary {
  long commands{0}, bad_commands{0}, lost_commands{0}, blocks{0}, resets{0};
  std::array<double, 2> max_abs_current_A{};  ///< per joint, over every command applied
  std::array<double, 2> last_current_A{};     ///< what the last applied command asks for
  std::array<int, 2> last_on{};               ///< its enable digits per joint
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
