// The program that runs on the arm (axo-arm): packs in, a link to the arm's I/O, one control step
// per measurement, a log, and every way of stopping ending in zero current.
//
// The loop's time is the link's clock (the board's milliseconds, the plant's time) from the first
// measurement on: the trajectory and the EMG grid follow the measurements, not the wall clock,
// while the silence watchdog and the tick timing use CLOCK_MONOTONIC.
//
// Per tick: wait for the link's measurement (at most 45 ms after the last command, which the board
// answers, so that the zero command is on the wire within 50 ms even with a few ms of wake-up
// latency; the wait is sliced so that SIGINT/SIGTERM act within 20 ms in every state), check it
// (finite, not at an ADC rail or faster than 20 rad/s at the joint, inside the joint's range of
// motion within 2 degrees), form the references (hold the posture at start, follow a trajectory,
// or the elbow's admittance / torque mode from the streaming EMG estimator), run the computed-
// torque controller (which clamps every current to the compiled-in limits), send (with each
// driver's enable: a joint the controller does not drive is disabled), and hand the
// tick's record to the log writer thread. Any fault (silence, a malformed line, a bad reading, a
// device error) commands zero current on the same tick, latches, and ends the run with exit 2.
// SIGINT / SIGTERM end it with zero current and exit 0; any other signal that would kill the
// process is answered as arm_signals.hpp says (the zero frame from the handler, then exit 2, or
// death by the signal for a synchronous fault); SIGHUP reloads the packs from their paths
// on a helper thread and swaps them in between two ticks if, and only if, they verify.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "axo/arm/arm_link.hpp"
#include "axo/arm/arm_mode.hpp"
#include "axo/arm/arm_signals.hpp"
#include "axo/arm/emg_source.hpp"
#include "axo/arm/stop_reason.hpp"
#include "axo/arm/trajectory_file.hpp"
#include "axo/models/pack/pack_signature.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"

namespace axo::arm {

struct PackPaths {
  std::string arm, muscle;  ///< muscle may be empty
  std::optional<models::PublicKey> trust;
  bool allow_poor{false};  ///< run packs marked poor (runtime::PackTrust::allow_poor)
};

struct LoadedPacks {
  runtime::ConfigPtr arm;
  runtime::MuscleConfigPtr muscle;  ///< null without a muscle pack
};

/// Reads, verifies (checksum, ranges and, with a trusted key, the signature) and loads the packs.
/// Throws runtime::PackError naming the file and the field.
LoadedPacks load_packs(const PackPaths& paths);

struct ArmProgramOptions {
  ArmMode mode{ArmMode::hold};
  const JointTrajectory* trajectory{nullptr};  ///< for ArmMode::trajectory
  std::vector<std::string> emg_sources;        ///< for admittance / torque
  /// In-process EMG instead of (or beside) the sources: called once per tick with the loop time;
  /// hands every EMG row that has arrived by then to the sink (a simulated wearer).
  std::function<void(double t_s, const std::function<void(const EmgRow&)>& sink)> emg_feed;
  double duration_s{0.0};  ///< 0: until a signal (trajectory: its end + settle_s)
  double settle_s{1.0};
  double silence_timeout_s{0.045};     ///< see above: zero on the wire within 50 ms
  double first_sample_timeout_s{3.0};  ///< the first measurement: a board that boots on open
  double start_tolerance_rad{0.10};    ///< trajectory start vs the posture measured at start
  double range_tolerance_rad{2.0 * 3.14159265358979323846 / 180.0};
  std::string log_dir;
  bool e3_log{false};
  runtime::PidGains gains{};
  /// Undo the first-order filter the link's velocity reading went through (w = y + tau dy/dt, tau
  /// from the link): the computed torque then damps with the arm's velocity, not one 32 ms old.
  bool undo_velocity_filter{true};
  std::function<void(const std::string&)> say;  ///< messages for a person (stderr)
};

struct ArmRunStats {
  std::int64_t ticks{0};
  std::int64_t deadline_misses{0};  ///< ticks that came later than 1.5 periods after the previous
                                    ///< one, or whose own work took longer than a period
  double worst_tick_us{0}, mean_tick_us{0};  ///< measurement in -> command out
  double worst_period_us{0};                 ///< the longest time between two measurements
  double rate_Hz{0};  ///< measurements per second from the first to the last (CLOCK_MONOTONIC)
  std::int64_t reloads{0}, reloads_refused{0};
  std::size_t log_dropped{0};
  std::size_t emg_rows{0}, emg_rejected{0};
  std::array<double, 2> max_abs_current_A{};  ///< the largest current commanded per joint
};

struct ArmRunResult {
  StopReason reason{StopReason::none};
  std::string detail;
  ArmRunStats stats;
  /// 0 finished or interrupted, 2 a fault.
  int exit_code() const { return is_fault(reason) ? 2 : 0; }
};

/// Runs until the duration ends, a signal arrives or a fault latches. Throws std::runtime_error
/// (before any non-zero current was sent) for a start that cannot be made: a log folder that
/// cannot be written, an EMG source that cannot be opened, a trajectory that does not start at
/// the measured posture. Whatever happens, the last command sent is zero current.
ArmRunResult run_arm(ArmLink& link, const PackPaths& paths, LoadedPacks packs,
                     const ArmProgramOptions& options);

/// Asks for SCHED_FIFO (priority 80) and mlockall; returns "" or what the system refused and why.
std::string request_realtime();

}  // namespace axo::arm
