#include "axo/arm/arm_program.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "axo/arm/arm_log_writer.hpp"
#include "axo/arm/arm_signals.hpp"
#include "axo/arm/emg_source.hpp"
#include "axo/arm/json_file.hpp"
#include "axo/runtime/safety_limits.hpp"
#include "axo/runtime/torque_estimator.hpp"

namespace axo::arm {

namespace {

nlohmann::json read_pack_file(const std::string& path) {
  try {
    return read_json_file(path);
  } catch (const std::runtime_error& e) {
    throw runtime::PackError(e.what());
  }
}

/// The longest single wait for the link: a stop request is acted on within it in every state.
constexpr double kWaitSlice_s = 0.020;

/// A reload running on a helper thread; the loop takes its result between two ticks.
class PackReloader {
 public:
  explicit PackReloader(PackPaths paths) : paths_(std::move(paths)) {}
  ~PackReloader() {
    if (thread_.joinable()) thread_.join();
  }
  void start() {
    if (busy_.exchange(true)) return;
    if (thread_.joinable()) thread_.join();
    thread_ = std::thread([this] {
      Result r;
      try {
        r.packs = load_packs(paths_);
        r.ok = true;
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      result_ = std::move(r);
      ready_.store(true, std::memory_order_release);
    });
  }
  struct Result {
    bool ok{false};
    LoadedPacks packs;
    std::string error;
  };
  bool ready() const noexcept { return ready_.load(std::memory_order_acquire); }
  Result take() {
    std::lock_guard<std::mutex> lock(mutex_);
    ready_.store(false);
    busy_.store(false);
    return std::move(result_);
  }

 private:
  PackPaths paths_;
  std::thread thread_;
  std::mutex mutex_;
  Result result_;
  std::atomic<bool> ready_{false}, busy_{false};
};

}  // namespace

LoadedPacks load_packs(const PackPaths& paths) {
  runtime::PackTrust trust;
  trust.key = paths.trust;
  trust.allow_poor = paths.allow_poor;
  LoadedPacks p;
  p.arm = runtime::load_arm_pack(read_pack_file(paths.arm), paths.arm, trust);
  if (!paths.muscle.empty())
    p.muscle = runtime::load_muscle_pack(read_pack_file(paths.muscle), paths.muscle, trust);
  return p;
}

std::string request_realtime() {
  std::string problems;
  sched_param sp{};
  sp.sched_priority = 80;
  if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    problems += std::string("SCHED_FIFO refused (") + std::strerror(errno) +
                "; needs root or CAP_SYS_NICE and an RT budget)";
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    problems += std::string(problems.empty() ? "" : "; ") + "mlockall refused (" +
                std::strerror(errno) + "; raise RLIMIT_MEMLOCK or run as root)";
  return problems;
}

namespace {

using Clock = std::chrono::steady_clock;

StopReason stop_reason(runtime::ReadingFault f) {
  switch (f) {
    case runtime::ReadingFault::non_finite:
      return StopReason::non_finite;
    case runtime::ReadingFault::out_of_range:
      return StopReason::out_of_range;
    case runtime::ReadingFault::beyond_joint_range:
      return StopReason::beyond_joint_range;
    case runtime::ReadingFault::none:
      break;
  }
  return StopReason::none;
}

/// One run of the control loop: its state, and each step of a tick as a function. A step that
/// ends the run calls stop() (zero current first, then the stop row and note) and returns false.
class ArmLoop {
 public:
  ArmLoop(ArmLink& link, const PackPaths& paths, LoadedPacks packs, const ArmProgramOptions& opt)
      : link_(link),
        packs_(std::move(packs)),
        opt_(opt),
        log_(opt.log_dir, opt.e3_log),
        ctl_(packs_.arm, link.period_s(), opt.gains),
        reloader_(paths),
        period_(link.period_s()),
        lead_s_(opt.undo_velocity_filter ? link.velocity_filter_time_constant_s() : 0.0) {
    for (std::size_t k = 0; k < opt.emg_sources.size(); ++k)
      emg_.push_back(std::make_unique<EmgSource>(opt.emg_sources[k], static_cast<int>(k)));
    if (packs_.muscle) estimator_ = std::make_unique<runtime::TorqueEstimator>(packs_.muscle);
    log_.note(
        "axo-arm start: link " + link.describe() + "; mode " + to_string(opt.mode) + "; arm pack " +
        paths.arm + " " + packs_.arm->checksum +
        (packs_.muscle ? "; muscle pack " + paths.muscle + " " + packs_.muscle->checksum : ""));
    end_s_ = opt.duration_s;
    if (opt.mode == ArmMode::trajectory && end_s_ <= 0)
      end_s_ = opt.trajectory->end_s() - opt.trajectory->start_s() + opt.settle_s;
  }

  ArmRunResult run() {
    for (;;) {
      if (!handle_requests()) break;
      LinkSample s;
      const auto measured = measure(s);
      if (measured == Measured::wait_on) continue;
      if (measured == Measured::stopped) break;
      if (!check_reading(s)) break;
      if (st().ticks == 0) take_start_posture(s);
      update_human_torque(s);
      if (!control(s)) break;
      if (end_s_ > 0 && last_t_ >= end_s_) {
        stop(StopReason::finished, "");
        break;
      }
    }
    return finish();
  }

 private:
  enum class Measured { sample, wait_on, stopped };

  ArmRunStats& st() { return result_.stats; }
  void say(const std::string& s) const {
    if (opt_.say) opt_.say(s);
  }

  /// Zero current, then the stop row (when the stop happened on the loop's clock, after the last
  /// measurement) and the note.
  void stop(StopReason r, const std::string& why) {
    link_.send_zero();
    result_.reason = r;
    result_.detail = why;
    const double since = std::chrono::duration<double>(Clock::now() - last_sample_).count();
    rec_.t_s = std::max(std::nextafter(last_t_, 1e300), last_t_ + since);
    rec_.tick = st().ticks;
    rec_.fault = static_cast<std::uint8_t>(r);
    rec_.enabled = false;
    for (auto& j : rec_.joint) {
      j.current_cmd_A = 0;
      j.pwm = 0;
      j.dir = 0;
      j.on = 0;
    }
    log_.push(rec_);
    log_.note(std::string("stop: ") + to_string(r) + (why.empty() ? "" : ": " + why));
  }

  /// Signals (a fatal one, a stop) end the run; SIGHUP starts a reload; a finished reload is
  /// taken between two ticks.
  bool handle_requests() {
    if (const int sig = arm_fatal_signal()) {
      // The handler has already written the zero frame; this is the orderly end.
      const char* abbrev = ::sigabbrev_np(sig);
      stop(StopReason::signal, std::string("SIG") + (abbrev ? abbrev : std::to_string(sig)));
      return false;
    }
    if (arm_stop_requested()) {
      stop(StopReason::interrupted, "signal");
      return false;
    }
    if (arm_take_reload_request()) {
      reloader_.start();
      say("SIGHUP: reloading the packs");
    }
    if (reloader_.ready()) take_reload();
    return true;
  }

  void take_reload() {
    PackReloader::Result r = reloader_.take();
    if (!r.ok) {
      ++st().reloads_refused;
      say("reload refused, the running packs stay: " + r.error);
      log_.note("reload refused, the running packs stay: " + r.error);
      return;
    }
    ctl_.request_config(r.packs.arm);
    if (r.packs.muscle) {
      estimator_ = std::make_unique<runtime::TorqueEstimator>(r.packs.muscle);
      packs_.muscle = r.packs.muscle;
    }
    ++st().reloads;
    say("reloaded: arm pack " + r.packs.arm->checksum);
    log_.note("reloaded: arm pack " + r.packs.arm->checksum);
  }

  /// 1. The measurement. The watchdog runs from the last command sent (the board answers
  /// commands: it cannot be silent before it was asked), or from the start for the first one;
  /// the wait is cut into slices so that a stop request is seen within one slice in every state.
  Measured measure(LinkSample& s) {
    std::string error;
    // The first measurement may take longer: an Arduino-class board resets when its port is
    // opened and boots for a second or two before it answers (its drivers disabled meanwhile).
    const double budget = st().ticks == 0 ? opt_.first_sample_timeout_s : opt_.silence_timeout_s;
    const double left = budget - std::chrono::duration<double>(Clock::now() - watch_from_).count();
    const ArmLink::Wait w = link_.wait(s, std::min(left, kWaitSlice_s), error);
    t_in_ = Clock::now();
    for (std::string note; link_.take_note(note);) {
      say(note);
      log_.note(note);
    }
    if (w == ArmLink::Wait::timeout) {
      if (arm_stop_requested() || arm_fatal_signal() ||
          t_in_ - watch_from_ < std::chrono::duration<double>(budget))
        return Measured::wait_on;  // a stop request is handled at the top; otherwise wait on
      stop(StopReason::silence, "no complete measurement for " +
                                    std::to_string(static_cast<int>(budget * 1000)) + " ms" +
                                    (st().ticks == 0 ? " since the start (is the board running?)"
                                                     : " after the last command"));
      return Measured::stopped;
    }
    if (w == ArmLink::Wait::malformed || w == ArmLink::Wait::failed) {
      stop(w == ArmLink::Wait::malformed ? StopReason::malformed : StopReason::link_error, error);
      return Measured::stopped;
    }
    const double gap_us = std::chrono::duration<double, std::micro>(t_in_ - last_sample_).count();
    if (st().ticks > 0) {
      st().worst_period_us = std::max(st().worst_period_us, gap_us);
      if (gap_us > 1.5 * period_ * 1e6) ++st().deadline_misses;
    }
    last_sample_ = t_in_;
    if (st().ticks == 0) first_sample_ = t_in_;
    return advance_clock(s) ? Measured::sample : Measured::stopped;
  }

  /// The link's clock must advance: a measurement stamped at or before the previous one is a
  /// repeated block or a board that restarted; the log's times stay strictly increasing.
  bool advance_clock(const LinkSample& s) {
    const bool first = !t_link0_;
    if (first) t_link0_ = s.time_s;
    const double t = s.time_s - *t_link0_;
    if (!first && !(t > last_t_)) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "the link's clock did not advance: a measurement at %.3f s after one at %.3f s "
                    "(a repeated block, or the board restarted)",
                    t, last_t_);
      stop(StopReason::malformed, why);
      return false;
    }
    last_t_ = t;
    return true;
  }

  /// 2. The reading into the tick's log row, and through the safety limits' checks
  /// (runtime::check_joint_reading): a bad one stops the arm.
  bool check_reading(const LinkSample& s) {
    rec_ = ArmLogRecord{};
    rec_.t_s = last_t_;
    rec_.tick = st().ticks;
    rec_.mode = opt_.mode;
    for (int j = 0; j < 2; ++j) {
      const JointReading& r = s.joint[j];
      ArmLogJoint& lj = rec_.joint[j];
      lj.theta_rad = r.theta_rad;
      lj.dtheta_rad_s = r.dtheta_rad_s;
      lj.current_meas_A = r.current_A;
      lj.angle_counts = s.counts[j][0];
      lj.velocity_counts = s.counts[j][1];
      lj.current_counts = s.counts[j][2];
    }
    for (int j = 0; j < 2; ++j) {
      const runtime::RawJointReading raw{s.joint[j].theta_rad, s.joint[j].dtheta_rad_s,
                                         s.joint[j].current_A, s.counts[j][1],
                                         s.counts[j][2],       kEsconAdcMax};
      const runtime::ReadingVerdict v =
          runtime::check_joint_reading(j, raw, opt_.range_tolerance_rad);
      if (v.fault != runtime::ReadingFault::none) {
        stop(stop_reason(v.fault), v.why);
        return false;
      }
    }
    return true;
  }

  /// The first tick: the measured posture is the hold; a trajectory must start there.
  void take_start_posture(const LinkSample& s) {
    hold_ = {s.joint[0].theta_rad, s.joint[1].theta_rad};
    if (opt_.mode != ArmMode::trajectory) return;
    const auto first = opt_.trajectory->first();
    for (int j = 0; j < 2; ++j)
      if (std::abs(first[j] - hold_[j]) > opt_.start_tolerance_rad) {
        log_.note("refused: trajectory does not start at the measured posture");
        throw std::runtime_error(
            std::string("--trajectory starts at ") + (j == 0 ? "shoulder " : "elbow ") +
            std::to_string(first[j]) + " rad but the arm is at " + std::to_string(hold_[j]) +
            " rad (more than " + std::to_string(opt_.start_tolerance_rad) +
            " rad away): move the arm to the start or begin the file where the arm is");
      }
  }

  /// 3. EMG and the human torque (100 Hz grid).
  void update_human_torque(const LinkSample& s) {
    if (!estimator_) return;
    const double t = last_t_;
    auto push = [&](const EmgRow& row) {
      if (!emg_offset_) emg_offset_ = row.time_s - t;
      estimator_->push_emg(row.band, row.time_s, row.pods);
    };
    for (auto& src : emg_) src->poll(push);
    if (opt_.emg_feed) opt_.emg_feed(t, push);
    if (t >= next_grid_s_) {
      const double grid = emg_offset_ ? t + *emg_offset_ : t;
      human_torque_ = estimator_->grid_step(grid, s.joint[1].theta_rad * 180 / M_PI,
                                            s.joint[0].theta_rad * 180 / M_PI);
      next_grid_s_ = (next_grid_s_ == 0.0 ? t : next_grid_s_) + 0.01;
      if (next_grid_s_ < t) next_grid_s_ = t + 0.01;
    }
    rec_.stale_emg = estimator_->stale();
  }

  /// 4a. The controller's input: the measurement (the driver's velocity filter undone when
  /// asked), the references of the mode, the human torque.
  runtime::ControllerInput controller_input(const LinkSample& s) {
    const double t = last_t_;
    runtime::ControllerInput in;
    in.enable = true;
    in.human_torque_Nm = human_torque_;
    for (int j = 0; j < 2; ++j) {
      in.theta_rad[j] = s.joint[j].theta_rad;
      in.dtheta_rad_s[j] = s.joint[j].dtheta_rad_s;
      if (lead_s_ > 0 && st().ticks > 0 && t > prev_t_) {
        // Undo the driver's first-order "averaged speed" filter: w = y + tau dy/dt.
        in.dtheta_rad_s[j] += lead_s_ * (s.joint[j].dtheta_rad_s - prev_y_[j]) / (t - prev_t_);
      }
      prev_y_[j] = s.joint[j].dtheta_rad_s;
      in.theta_ref_rad[j] = hold_[j];
    }
    prev_t_ = t;
    if (opt_.mode == ArmMode::trajectory) {
      const auto r = opt_.trajectory->at(opt_.trajectory->start_s() + t);
      for (int j = 0; j < 2; ++j) {
        in.theta_ref_rad[j] = r[j].theta_rad;
        in.dtheta_ref_rad_s[j] = r[j].dtheta_rad_s;
        in.ddtheta_ref_rad_s2[j] = r[j].ddtheta_rad_s2;
      }
    }
    in.mode = opt_.mode == ArmMode::admittance ? runtime::ControlMode::admittance
              : opt_.mode == ArmMode::torque   ? runtime::ControlMode::torque
                                               : runtime::ControlMode::position;
    return in;
  }

  /// 4b. The controller's tick, the command sent, the tick logged.
  bool control(const LinkSample& s) {
    const runtime::ControllerInput in = controller_input(s);
    const runtime::ControllerOutput out = ctl_.tick(in);
    rec_.enabled = out.driver_enabled[0] || out.driver_enabled[1];
    rec_.human_torque_Nm = human_torque_;
    LinkCommand cmd;
    for (int j = 0; j < 2; ++j) {
      cmd.enable[j] = out.driver_enabled[j];
      cmd.current_A[j] = out.driver_enabled[j] ? out.current_A[j] : 0.0;
      cmd.theta_ref_rad[j] = in.theta_ref_rad[j];
      cmd.dtheta_ref_rad_s[j] = in.dtheta_ref_rad_s[j];
    }
    if (in.mode == runtime::ControlMode::admittance) {
      cmd.dtheta_ref_rad_s[1] = ctl_.admittance_velocity_rad_s();
      cmd.theta_ref_rad[1] = in.theta_rad[1] + period_ * ctl_.admittance_velocity_rad_s();
    }
    LinkEcho echo;
    try {
      echo = link_.send(cmd);
    } catch (const std::exception& e) {
      stop(StopReason::link_error, e.what());
      return false;
    }
    watch_from_ = Clock::now();
    log_tick(in, cmd, echo);
    return true;
  }

  void log_tick(const runtime::ControllerInput& in, const LinkCommand& cmd, const LinkEcho& echo) {
    const double tick_us = std::chrono::duration<double, std::micro>(Clock::now() - t_in_).count();
    for (int j = 0; j < 2; ++j) {
      ArmLogJoint& lj = rec_.joint[j];
      lj.theta_ref_rad = cmd.theta_ref_rad[j];
      lj.dtheta_ref_rad_s = cmd.dtheta_ref_rad_s[j];
      lj.ddtheta_ref_rad_s2 = in.ddtheta_ref_rad_s2[j];
      lj.integral_error_rad_s = ctl_.integral_error()[j];
      lj.current_cmd_A = echo.current_A[j];
      lj.pwm = echo.pwm[j];
      lj.dir = echo.dir[j];
      lj.on = echo.on[j];
      st().max_abs_current_A[j] = std::max(st().max_abs_current_A[j], std::abs(echo.current_A[j]));
    }
    rec_.tick_us = tick_us;
    log_.push(rec_);
    ++st().ticks;
    tick_sum_us_ += tick_us;
    st().worst_tick_us = std::max(st().worst_tick_us, tick_us);
    if (tick_us > period_ * 1e6) ++st().deadline_misses;
  }

  ArmRunResult finish() {
    ArmRunStats& stats = st();
    stats.mean_tick_us = stats.ticks ? tick_sum_us_ / static_cast<double>(stats.ticks) : 0.0;
    if (stats.ticks > 1)
      stats.rate_Hz = static_cast<double>(stats.ticks - 1) /
                      std::chrono::duration<double>(last_sample_ - first_sample_).count();
    for (auto& src : emg_) {
      stats.emg_rows += src->rows_read();
      stats.emg_rejected += src->rows_rejected();
    }
    link_.send_zero();
    stats.log_dropped = log_.close();
    return result_;
  }

  ArmLink& link_;
  LoadedPacks packs_;
  const ArmProgramOptions& opt_;
  ArmRunResult result_;
  ArmLogWriter log_;
  std::vector<std::unique_ptr<EmgSource>> emg_;
  runtime::ComputedTorqueController ctl_;
  std::unique_ptr<runtime::TorqueEstimator> estimator_;
  PackReloader reloader_;
  const double period_, lead_s_;
  double end_s_{};

  std::optional<double> t_link0_;
  std::array<double, 2> hold_{};
  std::optional<double> emg_offset_;  ///< EMG clock minus loop clock
  double next_grid_s_{0.0}, human_torque_{0.0};
  Clock::time_point watch_from_{Clock::now()};  ///< the watchdog's start: the last command sent
  Clock::time_point last_sample_{watch_from_}, first_sample_{watch_from_}, t_in_{watch_from_};
  double tick_sum_us_{0.0};
  ArmLogRecord rec_;
  double last_t_{0.0};  ///< loop time of the last measurement
  double prev_t_{0.0};
  std::array<double, 2> prev_y_{};
};

/// Refuses a run that cannot work before anything is opened: a mode without its pack, EMG or
/// trajectory.
void check_run_options(const LoadedPacks& packs, const ArmProgramOptions& opt) {
  const bool emg_mode = opt.mode == ArmMode::admittance || opt.mode == ArmMode::torque;
  if (emg_mode && !packs.muscle)
    throw std::runtime_error(std::string("--") + to_string(opt.mode) + " needs --muscle PACK");
  if (emg_mode && opt.emg_sources.empty() && !opt.emg_feed)
    throw std::runtime_error(std::string("--") + to_string(opt.mode) + " needs --emg SOURCE");
  if (opt.mode == ArmMode::trajectory && !opt.trajectory)
    throw std::runtime_error("--trajectory: no trajectory given");
}

}  // namespace

ArmRunResult run_arm(ArmLink& link, const PackPaths& paths, LoadedPacks packs,
                     const ArmProgramOptions& opt) {
  // Whatever happens from here on, the link ends on zero current.
  struct ZeroOnExit {
    ArmLink& l;
    ~ZeroOnExit() { l.send_zero(); }
  } zero_on_exit{link};
  link.send_zero();
  check_run_options(packs, opt);
  if (!link.runs_low_level() && opt.say)
    opt.say("note: the " + link.describe() +
            " runs its own computed torque with its own compiled-in model; the arm pack's "
            "parameters cannot reach that core: axo-arm sends it references only");
  ArmLoop loop(link, paths, std::move(packs), opt);
  return loop.run();
}

}  // namespace axo::arm
