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

constexpr double kMaxJointSpeed_rad_s = 20.0;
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

ArmRunResult run_arm(ArmLink& link, const PackPaths& paths, LoadedPacks packs,
                     const ArmProgramOptions& opt) {
  using clock = std::chrono::steady_clock;
  auto say = [&](const std::string& s) {
    if (opt.say) opt.say(s);
  };
  ArmRunResult result;
  ArmRunStats& st = result.stats;
  // Whatever happens from here on, the link ends on zero current.
  struct ZeroOnExit {
    ArmLink& l;
    ~ZeroOnExit() { l.send_zero(); }
  } zero_on_exit{link};
  link.send_zero();

  const bool emg_mode = opt.mode == ArmMode::admittance || opt.mode == ArmMode::torque;
  if (emg_mode && !packs.muscle)
    throw std::runtime_error(std::string("--") + to_string(opt.mode) + " needs --muscle PACK");
  if (emg_mode && opt.emg_sources.empty() && !opt.emg_feed)
    throw std::runtime_error(std::string("--") + to_string(opt.mode) + " needs --emg SOURCE");
  if (opt.mode == ArmMode::trajectory && !opt.trajectory)
    throw std::runtime_error("--trajectory: no trajectory given");
  if (!link.runs_low_level())
    say("note: the " + link.describe() +
        " runs its own computed torque with its own compiled-in model; the arm pack's parameters "
        "cannot reach that core: axo-arm sends it references only");

  ArmLogWriter log(opt.log_dir, opt.e3_log);
  std::vector<std::unique_ptr<EmgSource>> emg;
  for (std::size_t k = 0; k < opt.emg_sources.size(); ++k)
    emg.push_back(std::make_unique<EmgSource>(opt.emg_sources[k], static_cast<int>(k)));

  const double period = link.period_s();
  runtime::ComputedTorqueController ctl(packs.arm, period, opt.gains);
  std::unique_ptr<runtime::TorqueEstimator> estimator;
  if (packs.muscle) estimator = std::make_unique<runtime::TorqueEstimator>(packs.muscle);
  PackReloader reloader(paths);
  log.note("axo-arm start: link " + link.describe() + "; mode " + to_string(opt.mode) +
           "; arm pack " + paths.arm + " " + packs.arm->checksum +
           (packs.muscle ? "; muscle pack " + paths.muscle + " " + packs.muscle->checksum : ""));

  std::optional<double> t_link0;
  std::array<double, 2> hold{};
  double end_s = opt.duration_s;
  if (opt.mode == ArmMode::trajectory && end_s <= 0)
    end_s = opt.trajectory->end_s() - opt.trajectory->start_s() + opt.settle_s;
  std::optional<double> emg_offset;  // EMG clock minus loop clock
  double next_grid_s = 0.0, human_torque = 0.0;
  auto watch_from = clock::now();  // the watchdog's start: the last command sent
  auto last_sample = watch_from, first_sample = watch_from;
  double tick_sum_us = 0.0;
  ArmLogRecord rec;

  double last_t = 0.0;  // loop time of the last measurement
  double prev_t = 0.0;
  const double lead_s = opt.undo_velocity_filter ? link.velocity_filter_time_constant_s() : 0.0;
  std::array<double, 2> prev_y{};
  auto stop = [&](StopReason r, const std::string& why) {
    link.send_zero();
    result.reason = r;
    result.detail = why;
    // The stop row: when the stop happened on the loop's clock (after the last measurement).
    const double since = std::chrono::duration<double>(clock::now() - last_sample).count();
    rec.t_s = std::max(std::nextafter(last_t, 1e300), last_t + since);
    rec.tick = st.ticks;
    rec.fault = static_cast<std::uint8_t>(r);
    rec.enabled = false;
    for (auto& j : rec.joint) {
      j.current_cmd_A = 0;
      j.pwm = 0;
      j.dir = 0;
      j.on = 0;
    }
    log.push(rec);
    log.note(std::string("stop: ") + to_string(r) + (why.empty() ? "" : ": " + why));
  };

  for (;;) {
    if (const int sig = arm_fatal_signal()) {
      // The handler has already written the zero frame; this is the orderly end.
      const char* abbrev = ::sigabbrev_np(sig);
      stop(StopReason::signal, std::string("SIG") + (abbrev ? abbrev : std::to_string(sig)));
      break;
    }
    if (arm_stop_requested()) {
      stop(StopReason::interrupted, "signal");
      break;
    }
    if (arm_take_reload_request()) {
      reloader.start();
      say("SIGHUP: reloading the packs");
    }
    if (reloader.ready()) {
      PackReloader::Result r = reloader.take();
      if (r.ok) {
        ctl.request_config(r.packs.arm);
        if (r.packs.muscle) {
          estimator = std::make_unique<runtime::TorqueEstimator>(r.packs.muscle);
          packs.muscle = r.packs.muscle;
        }
        ++st.reloads;
        say("reloaded: arm pack " + r.packs.arm->checksum);
        log.note("reloaded: arm pack " + r.packs.arm->checksum);
      } else {
        ++st.reloads_refused;
        say("reload refused, the running packs stay: " + r.error);
        log.note("reload refused, the running packs stay: " + r.error);
      }
    }

    // 1. The measurement. The watchdog runs from the last command sent (the board answers
    // commands: it cannot be silent before it was asked), or from the start for the first one;
    // the wait is cut into slices so that a stop request is seen within one slice in every state.
    LinkSample s;
    std::string error;
    // The first measurement may take longer: an Arduino-class board resets when its port is
    // opened and boots for a second or two before it answers (its drivers disabled meanwhile).
    const double budget = st.ticks == 0 ? opt.first_sample_timeout_s : opt.silence_timeout_s;
    const double left = budget - std::chrono::duration<double>(clock::now() - watch_from).count();
    const ArmLink::Wait w = link.wait(s, std::min(left, kWaitSlice_s), error);
    const auto t_in = clock::now();
    for (std::string note; link.take_note(note);) {
      say(note);
      log.note(note);
    }
    if (w == ArmLink::Wait::timeout) {
      if (arm_stop_requested() || arm_fatal_signal() ||
          t_in - watch_from < std::chrono::duration<double>(budget))
        continue;  // a stop request is handled at the top; otherwise wait on
      stop(StopReason::silence, "no complete measurement for " +
                                    std::to_string(static_cast<int>(budget * 1000)) + " ms" +
                                    (st.ticks == 0 ? " since the start (is the board running?)"
                                                   : " after the last command"));
      break;
    }
    if (w == ArmLink::Wait::malformed) {
      stop(StopReason::malformed, error);
      break;
    }
    if (w == ArmLink::Wait::failed) {
      stop(StopReason::link_error, error);
      break;
    }
    const double gap_us = std::chrono::duration<double, std::micro>(t_in - last_sample).count();
    if (st.ticks > 0) {
      st.worst_period_us = std::max(st.worst_period_us, gap_us);
      if (gap_us > 1.5 * period * 1e6) ++st.deadline_misses;
    }
    last_sample = t_in;
    if (st.ticks == 0) first_sample = t_in;
    const bool first = !t_link0;
    if (first) t_link0 = s.time_s;
    const double t = s.time_s - *t_link0;
    // The link's clock must advance: a measurement stamped at or before the previous one is a
    // repeated block or a board that restarted; the log's times stay strictly increasing.
    if (!first && !(t > last_t)) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "the link's clock did not advance: a measurement at %.3f s after one at %.3f s "
                    "(a repeated block, or the board restarted)",
                    t, last_t);
      stop(StopReason::malformed, why);
      break;
    }
    last_t = t;

    // 2. Check the reading.
    rec = ArmLogRecord{};
    rec.t_s = t;
    rec.tick = st.ticks;
    rec.mode = opt.mode;
    StopReason bad = StopReason::none;
    std::string why;
    for (int j = 0; j < 2; ++j) {
      const JointReading& r = s.joint[j];
      ArmLogJoint& lj = rec.joint[j];
      lj.theta_rad = r.theta_rad;
      lj.dtheta_rad_s = r.dtheta_rad_s;
      lj.current_meas_A = r.current_A;
      lj.angle_counts = s.counts[j][0];
      lj.velocity_counts = s.counts[j][1];
      lj.current_counts = s.counts[j][2];
      const char* name = j == 0 ? "shoulder" : "elbow";
      const auto& L = runtime::kSafetyLimits[j];
      if (bad != StopReason::none) continue;
      if (!std::isfinite(r.theta_rad) || !std::isfinite(r.dtheta_rad_s) ||
          !std::isfinite(r.current_A)) {
        bad = StopReason::non_finite;
        why = std::string(name) + ": a reading is not finite";
      } else if (s.counts[j][1] == 0 || s.counts[j][1] == kEsconAdcMax || s.counts[j][2] == 0 ||
                 s.counts[j][2] == kEsconAdcMax ||
                 std::abs(r.dtheta_rad_s) > kMaxJointSpeed_rad_s) {
        bad = StopReason::out_of_range;
        why = std::string(name) + ": velocity " + std::to_string(r.dtheta_rad_s) +
              " rad/s or current " + std::to_string(r.current_A) +
              " A is at the ADC's rail or impossible";
      } else if (r.theta_rad < L.min_angle_rad - opt.range_tolerance_rad ||
                 r.theta_rad > L.max_angle_rad + opt.range_tolerance_rad) {
        bad = StopReason::beyond_joint_range;
        why = std::string(name) + ": angle " + std::to_string(r.theta_rad * 180 / M_PI) +
              " deg is outside its range of motion [" +
              std::to_string(L.min_angle_rad * 180 / M_PI) + ", " +
              std::to_string(L.max_angle_rad * 180 / M_PI) + "] deg";
      }
    }
    if (bad != StopReason::none) {
      stop(bad, why);
      break;
    }
    if (st.ticks == 0) {
      hold = {s.joint[0].theta_rad, s.joint[1].theta_rad};
      if (opt.mode == ArmMode::trajectory) {
        const auto first = opt.trajectory->first();
        for (int j = 0; j < 2; ++j)
          if (std::abs(first[j] - hold[j]) > opt.start_tolerance_rad) {
            log.note("refused: trajectory does not start at the measured posture");
            throw std::runtime_error(
                std::string("--trajectory starts at ") + (j == 0 ? "shoulder " : "elbow ") +
                std::to_string(first[j]) + " rad but the arm is at " + std::to_string(hold[j]) +
                " rad (more than " + std::to_string(opt.start_tolerance_rad) +
                " rad away): move the arm to the start or begin the file where the arm is");
          }
      }
    }

    // 3. EMG and the human torque (100 Hz grid).
    if (estimator) {
      auto push = [&](const EmgRow& row) {
        if (!emg_offset) emg_offset = row.time_s - t;
        estimator->push_emg(row.band, row.time_s, row.pods);
      };
      for (auto& src : emg) src->poll(push);
      if (opt.emg_feed) opt.emg_feed(t, push);
      if (t >= next_grid_s) {
        const double grid = emg_offset ? t + *emg_offset : t;
        human_torque = estimator->grid_step(grid, s.joint[1].theta_rad * 180 / M_PI,
                                            s.joint[0].theta_rad * 180 / M_PI);
        next_grid_s = (next_grid_s == 0.0 ? t : next_grid_s) + 0.01;
        if (next_grid_s < t) next_grid_s = t + 0.01;
      }
      rec.stale_emg = estimator->stale();
    }

    // 4. References and the controller.
    runtime::ControllerInput in;
    in.enable = true;
    in.human_torque_Nm = human_torque;
    for (int j = 0; j < 2; ++j) {
      in.theta_rad[j] = s.joint[j].theta_rad;
      in.dtheta_rad_s[j] = s.joint[j].dtheta_rad_s;
      if (lead_s > 0 && st.ticks > 0 && t > prev_t) {
        // Undo the driver's first-order "averaged speed" filter: w = y + tau dy/dt.
        in.dtheta_rad_s[j] += lead_s * (s.joint[j].dtheta_rad_s - prev_y[j]) / (t - prev_t);
      }
      prev_y[j] = s.joint[j].dtheta_rad_s;
      in.theta_ref_rad[j] = hold[j];
    }
    prev_t = t;
    if (opt.mode == ArmMode::trajectory) {
      const auto r = opt.trajectory->at(opt.trajectory->start_s() + t);
      for (int j = 0; j < 2; ++j) {
        in.theta_ref_rad[j] = r[j].theta_rad;
        in.dtheta_ref_rad_s[j] = r[j].dtheta_rad_s;
        in.ddtheta_ref_rad_s2[j] = r[j].ddtheta_rad_s2;
      }
    }
    in.mode = opt.mode == ArmMode::admittance ? runtime::ControlMode::admittance
              : opt.mode == ArmMode::torque   ? runtime::ControlMode::torque
                                              : runtime::ControlMode::position;
    const runtime::ControllerOutput out = ctl.tick(in);
    rec.enabled = out.driver_enabled[0] || out.driver_enabled[1];
    rec.human_torque_Nm = human_torque;
    LinkCommand cmd;
    for (int j = 0; j < 2; ++j) {
      cmd.enable[j] = out.driver_enabled[j];
      cmd.current_A[j] = out.driver_enabled[j] ? out.current_A[j] : 0.0;
      cmd.theta_ref_rad[j] = in.theta_ref_rad[j];
      cmd.dtheta_ref_rad_s[j] = in.dtheta_ref_rad_s[j];
    }
    if (in.mode == runtime::ControlMode::admittance) {
      cmd.dtheta_ref_rad_s[1] = ctl.admittance_velocity_rad_s();
      cmd.theta_ref_rad[1] = in.theta_rad[1] + period * ctl.admittance_velocity_rad_s();
    }
    LinkEcho echo;
    try {
      echo = link.send(cmd);
    } catch (const std::exception& e) {
      stop(StopReason::link_error, e.what());
      break;
    }
    watch_from = clock::now();
    const double tick_us = std::chrono::duration<double, std::micro>(clock::now() - t_in).count();
    for (int j = 0; j < 2; ++j) {
      ArmLogJoint& lj = rec.joint[j];
      lj.theta_ref_rad = cmd.theta_ref_rad[j];
      lj.dtheta_ref_rad_s = cmd.dtheta_ref_rad_s[j];
      lj.ddtheta_ref_rad_s2 = in.ddtheta_ref_rad_s2[j];
      lj.integral_error_rad_s = ctl.integral_error()[j];
      lj.current_cmd_A = echo.current_A[j];
      lj.pwm = echo.pwm[j];
      lj.dir = echo.dir[j];
      lj.on = echo.on[j];
      st.max_abs_current_A[j] = std::max(st.max_abs_current_A[j], std::abs(echo.current_A[j]));
    }
    rec.tick_us = tick_us;
    log.push(rec);
    ++st.ticks;
    tick_sum_us += tick_us;
    st.worst_tick_us = std::max(st.worst_tick_us, tick_us);
    if (tick_us > period * 1e6) ++st.deadline_misses;
    if (end_s > 0 && t >= end_s) {
      stop(StopReason::finished, "");
      break;
    }
  }
  st.mean_tick_us = st.ticks ? tick_sum_us / static_cast<double>(st.ticks) : 0.0;
  if (st.ticks > 1)
    st.rate_Hz = static_cast<double>(st.ticks - 1) /
                 std::chrono::duration<double>(last_sample - first_sample).count();
  for (auto& src : emg) {
    st.emg_rows += src->rows_read();
    st.emg_rejected += src->rows_rejected();
  }
  link.send_zero();
  st.log_dropped = log.close();
  return result;
}

}  // namespace axo::arm
