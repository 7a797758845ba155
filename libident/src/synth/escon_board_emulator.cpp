#include "axo/ident/synth/escon_board_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/serial_port.hpp"
#include "axo/ident/base/random_stream.hpp"

namespace axo::ident {

namespace {

double now_s() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct File {
  std::FILE* f{nullptr};
  explicit File(const std::string& path) {
    if (path.empty()) return;
    f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  }
  ~File() {
    if (f) std::fclose(f);
  }
};

/// An Arduino-class board's serial receive buffer [bytes].
constexpr std::size_t kReceiveBuffer = 64;

/// One run of the board: the arm on its own clock, the firmware's tasks, the wire.
class BoardRun {
 public:
  BoardRun(const EsconBoardOptions& o, int master, EsconBoardSummary& sum)
      : o_(o),
        master_(master),
        sum_(sum),
        plant_(o.truth, o.initial, o.plant),
        rng_(derive_seed(o.seed, "escon-board")),
        cmd_log_(o.command_log),
        state_log_(o.state_log),
        digits_(arm::escon_command_length(o.wiring.firmware) - 1) {
    if (cmd_log_.f)
      std::fputs("t_s,command,shoulder_A,elbow_A,shoulder_on,elbow_on,applied,monotonic_s\n",
                 cmd_log_.f);
    if (state_log_.f)
      std::fputs("t_s,shoulder_rad,elbow_rad,shoulder_rad_s,elbow_rad_s,shoulder_A,elbow_A\n",
                 state_log_.f);
  }

  void run(const std::atomic<bool>& stop) {
    start_ = now_s();
    next_physics_ = start_ + o_.period_s;
    if (o_.pacing == BoardPacing::answer) {
      reset(start_);  // power-up
    } else {
      next_measure_ = start_ + o_.period_s;
    }
    while (!stop.load()) {
      wait_for_input(next_event());
      const double t = now_s();
      advance_arm(t);
      if (o_.pacing == BoardPacing::answer)
        run_firmware(t);
      else if (t >= next_measure_) {
        send_sample(t);
        next_measure_ = std::max(next_measure_ + o_.period_s, t);
      }
      if (o_.duration_s > 0 && t - start_ >= o_.duration_s) break;
    }
    if (cmd_log_.f) {
      flush_command_log(first_cmd_ >= 0 ? first_cmd_ : start_);
      std::fflush(cmd_log_.f);
    }
    sum_.final_state = released_ ? plant_.state() : o_.initial;
  }

 private:
  // --- time ---------------------------------------------------------------------------------
  double next_event() const {
    double t = next_physics_;
    if (booting_) t = std::min(t, boot_end_);
    if (measuring_ && !blocked_) t = std::min({t, next_measure_, next_command_});
    if (o_.pacing == BoardPacing::timer) t = std::min(t, next_measure_);
    return t;
  }

  void wait_for_input(double until) {
    const double t = now_s();
    const int ms = until > t ? static_cast<int>(std::ceil((until - t) * 1000.0)) : 0;
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, ms) <= 0 || !(p.revents & POLLIN)) return;
    char buf[512];
    const ssize_t got = ::read(master_, buf, sizeof buf);
    if (got <= 0) return;
    const double t_rx = now_s();
    // Packet mode: a first byte 0 is data; anything else is the line's control status.
    if (buf[0] != 0) {
      if ((buf[0] & (TIOCPKT_FLUSHREAD | TIOCPKT_FLUSHWRITE)) && o_.pacing == BoardPacing::answer)
        reset(t_rx);  // a client opened the port (and flushed it): the board resets
      return;
    }
    for (ssize_t k = 1; k < got; ++k) on_byte(buf[k], t_rx);
  }

  // --- the wire -------------------------------------------------------------------------------
  void on_byte(char c, double t_rx) {
    // What the firmware gets: nothing while it boots; then its receive buffer, while it has room.
    bool kept = true;
    if (o_.pacing == BoardPacing::answer) {
      kept = !booting_ && rx_.size() < kReceiveBuffer;
      if (kept) rx_ += c;
    }
    // What went on the wire, for the command log: every '$' and the digits after it.
    if (c == '$' && !wire_.empty()) log_wire_command(t_rx);
    if (c == '$') wire_lost_ = false;
    if (c == '$' || !wire_.empty()) {
      wire_ += c;
      wire_lost_ = wire_lost_ || !kept;
    } else {
      ++sum_.bad_commands;
    }
    if (wire_.size() == digits_ + 1) log_wire_command(t_rx);
    if (o_.pacing == BoardPacing::timer) {
      timer_rx_ += c;
      apply_timer_commands(t_rx);
    }
  }

  void log_wire_command(double t_rx) {
    const bool complete = wire_.size() == digits_ + 1;
    if (!complete || !arm::decode_escon_command(wire_, o_.wiring.firmware)) ++sum_.bad_commands;
    if (complete) ++sum_.commands;
    if (wire_lost_) ++sum_.lost_commands;
    if (cmd_log_.f) {
      const arm::EsconCommand cmd =
          arm::parse_command_as_firmware(std::string_view(wire_).substr(1), o_.wiring.firmware);
      const auto i = arm::decode_currents(o_.wiring, cmd);
      std::string text = wire_;
      for (char& ch : text)
        if (ch != '$' && (ch < '0' || ch > '9')) ch = '?';  // keep the CSV a CSV
      char line[160];
      std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%d,%d,%d,%.6f\n", text.c_str(), i[0], i[1],
                    cmd.on[o_.wiring.joint[0].channel - 1], cmd.on[o_.wiring.joint[1].channel - 1],
                    complete && !wire_lost_ ? 1 : 0, t_rx);
      pending_log_.push_back({t_rx, line});
      if (first_cmd_ >= 0) flush_command_log(first_cmd_);
    }
    wire_.clear();
  }

  /// Writes the command log's lines kept so far, their times counted from `base`: lines are kept
  /// until the first command is applied, so that those before it get negative times.
  void flush_command_log(double base) {
    for (const auto& [t, line] : pending_log_)
      std::fprintf(cmd_log_.f, "%.6f,%s", t - base, line.c_str());
    pending_log_.clear();
  }
  void apply(const arm::EsconCommand& cmd, double t) {
    if (first_cmd_ < 0) {
      first_cmd_ = t;
      if (cmd_log_.f) flush_command_log(first_cmd_);
    }
    applied_ = cmd;
    const auto i = arm::decode_currents(o_.wiring, cmd);
    if (i[0] != 0 || i[1] != 0) released_ = true;
    for (int j = 0; j < 2; ++j) {
      sum_.max_abs_current_A[j] = std::max(sum_.max_abs_current_A[j], std::abs(i[j]));
      sum_.last_on[j] = cmd.on[o_.wiring.joint[j].channel - 1];
    }
    sum_.last_current_A = i;
  }

  void apply_timer_commands(double t) {
    for (;;) {
      const auto dollar = timer_rx_.find('$');
      if (dollar == std::string::npos) {
        timer_rx_.clear();
        return;
      }
      timer_rx_.erase(0, dollar);
      if (timer_rx_.size() < digits_ + 1) return;
      if (const auto cmd =
              arm::decode_escon_command(timer_rx_.substr(0, digits_ + 1), o_.wiring.firmware)) {
        apply(*cmd, t);
        timer_rx_.erase(0, digits_ + 1);
      } else {
        timer_rx_.erase(0, 1);
      }
    }
  }

  // --- the firmware ---------------------------------------------------------------------------
  void reset(double t) {
    ++sum_.resets;
    applied_ = arm::kEsconDisable;  // the pins float low while it boots: drivers disabled
    booting_ = true;
    boot_end_ = t + o_.boot_s;
    measuring_ = blocked_ = false;
    rx_.clear();
    reset_at_ = t;
  }

  /// The command task's read: a complete command from the receive buffer, if there is one.
  std::optional<arm::EsconCommand> take_command() {
    const auto dollar = rx_.find('$');
    if (dollar == std::string::npos) {
      rx_.clear();
      return std::nullopt;
    }
    rx_.erase(0, dollar);
    if (rx_.size() < digits_ + 1) return std::nullopt;
    const arm::EsconCommand c = arm::parse_command_as_firmware(
        std::string_view(rx_).substr(1, digits_), o_.wiring.firmware);
    rx_.erase(0, digits_ + 1);
    return c;
  }

  void run_firmware(double t) {
    if (booting_) {
      if (t < boot_end_) return;
      booting_ = false;
      const std::string banner = std::string(arm::kEsconBootBanner) + "\r\n";
      if (::write(master_, banner.data(), banner.size()) < 0) return;
    }
    if (!measuring_) {  // the tasks start with the first complete command
      const auto c = take_command();
      if (!c) return;
      apply(*c, t);
      measuring_ = true;
      next_measure_ = t;
      next_command_ = t + 0.5 * o_.period_s;
    }
    // Both tasks, earliest due first (the measuring one first on a tie); while the command task
    // waits for its command, nothing else runs.
    for (int guard = 0; guard < 8; ++guard) {
      const bool measure_due = !blocked_ && t >= next_measure_;
      const bool command_due = t >= next_command_;
      if (measure_due && (!command_due || next_measure_ <= next_command_)) {
        send_sample(t);
        next_measure_ = catch_up(next_measure_, t);
        continue;
      }
      if (command_due) {
        const auto c = take_command();
        if (!c) {
          blocked_ = true;
          return;
        }
        blocked_ = false;
        apply(*c, t);
        next_command_ = catch_up(next_command_, t);
        continue;
      }
      return;
    }
  }

  /// The next release of a periodic task: one period on, and if that is already past, now (so a
  /// task that fell behind runs at most twice back to back).
  double catch_up(double due, double t) const { return std::max(due + o_.period_s, t); }

  // --- the arm and the measurements -----------------------------------------------------------
  void advance_arm(double t) {
    if (t < next_physics_) return;
    const auto i = arm::decode_currents(o_.wiring, applied_);
    while (t >= next_physics_) {
      if (released_) plant_.step(o_.period_s, i);
      next_physics_ += o_.period_s;
      if (state_log_.f && first_cmd_ >= 0) {
        const ArmState s = plant_.state();
        const auto ic = plant_.current_A();
        std::fprintf(state_log_.f, "%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f\n", t - first_cmd_,
                     s.theta_rad[0], s.theta_rad[1], s.dtheta_rad_s[0], s.dtheta_rad_s[1], ic[0],
                     ic[1]);
      }
    }
    if (next_physics_ < t) next_physics_ = t + o_.period_s;  // far behind: do not burst
  }

  bool active(double at, double t) const {
    return at >= 0 && first_cmd_ >= 0 && t - first_cmd_ >= at;
  }

  void send_sample(double t) {
    // The board's millisecond clock (from its reset); a sample that came late by most of a period
    // (a loaded machine) is still stamped after the previous one, as a microcontroller's is.
    board_ms_ = std::max(board_ms_ + 1, static_cast<long>(std::lround((t - reset_at_) * 1000.0)));
    if (active(o_.silence_at_s, t)) return;
    std::string out;
    if (active(o_.garbage_at_s, t)) {
      out = "#\x01garbage \xff line\r\n";
    } else {
      const ArmState s = released_ ? plant_.state() : o_.initial;
      const auto w = released_ ? plant_.averaged_motor_velocity_rad_s() : std::array<double, 2>{};
      const auto i = released_ ? plant_.current_A() : std::array<double, 2>{};
      std::array<arm::EsconChannelCounts, 2> ch{};
      for (int j = 0; j < 2; ++j) {
        const arm::JointWiring& wj = o_.wiring.joint[j];
        // ADC noise of noise_steps counts on each reading, before rounding.
        const double n = o_.noise_steps;
        ch[static_cast<std::size_t>(wj.channel - 1)] = arm::encode_counts(
            wj, board_ms_, s.theta_rad[j] + 0.296 * n * rng_.normal() * std::numbers::pi / 180.0,
            w[j] + 0.6141814 * n * rng_.normal(), i[j] + 0.005865 * n * rng_.normal());
      }
      for (int k = 0; k < 2; ++k) {
        if (active(o_.dead_channel_at_s, t) && o_.dead_channel == k + 1) continue;
        out += arm::encode_escon_block(ch[static_cast<std::size_t>(k)]);
      }
    }
    if (::write(master_, out.data(), out.size()) > 0) ++sum_.blocks;
  }

  const EsconBoardOptions& o_;
  int master_;
  EsconBoardSummary& sum_;
  ArmPlant plant_;
  RandomStream rng_;
  File cmd_log_, state_log_;
  std::size_t digits_;
  arm::EsconCommand applied_ = arm::kEsconDisable;
  bool released_{false}, booting_{false}, measuring_{false}, blocked_{false};
  bool wire_lost_{false};  ///< a byte of the command on the wire did not reach the firmware
  double start_{0}, next_physics_{0}, next_measure_{0}, next_command_{0}, boot_end_{0};
  double reset_at_{0}, first_cmd_{-1};
  long board_ms_{0};
  std::string wire_, rx_, timer_rx_;
  std::vector<std::pair<double, std::string>> pending_log_;
};

}  // namespace

EsconBoardEmulator::EsconBoardEmulator(EsconBoardOptions options) : o_(std::move(options)) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
    throw std::runtime_error(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
  const char* name = ::ptsname(master_);
  if (!name) throw std::runtime_error("ptsname failed");
  slave_path_ = name;
  // Keep one slave descriptor open ourselves so the master never sees a hang-up between clients;
  // raw mode on it is what a client would set anyway (clients flush stale input on open).
  slave_keepalive_ = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (slave_keepalive_ >= 0)
    arm::make_raw(slave_keepalive_, arm::escon_default_baud(o_.wiring.firmware));
  // Packet mode: a client's flush on opening the port reaches us as a control byte (the reset).
  int one = 1;
  if (::ioctl(master_, TIOCPKT, &one) != 0)
    throw std::runtime_error(std::string("TIOCPKT on the pseudo-terminal: ") +
                             std::strerror(errno));
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
}

EsconBoardEmulator::~EsconBoardEmulator() {
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (master_ >= 0) ::close(master_);
}

EsconBoardSummary EsconBoardEmulator::run(const std::atomic<bool>& stop) {
  EsconBoardSummary sum;
  BoardRun(o_, master_, sum).run(stop);
  return sum;
}

}  // namespace axo::ident
