#include "axo/ident/synth/escon_board_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/serial_port.hpp"
#include "axo/ident/optim/random_stream.hpp"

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
  if (slave_keepalive_ >= 0) arm::make_raw(slave_keepalive_, 230400);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
}

EsconBoardEmulator::~EsconBoardEmulator() {
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (master_ >= 0) ::close(master_);
}

EsconBoardSummary EsconBoardEmulator::run(const std::atomic<bool>& stop) {
  EsconBoardSummary sum;
  ArmPlant plant(o_.truth, o_.initial, o_.plant);
  RandomStream rng(derive_seed(o_.seed, "escon-board"));
  File cmd_log(o_.command_log), state_log(o_.state_log);
  if (cmd_log.f) std::fputs("t_s,command,shoulder_A,elbow_A\n", cmd_log.f);
  if (state_log.f)
    std::fputs("t_s,shoulder_rad,elbow_rad,shoulder_rad_s,elbow_rad_s,shoulder_A,elbow_A\n",
               state_log.f);
  std::array<double, 2> applied{};
  bool released = false;
  double first_cmd = -1;  // monotonic time of the first command
  std::string pending;
  const double start = now_s();
  double next = start + o_.period_s;
  long board_ms = 0;
  auto since_first = [&](double t) { return first_cmd < 0 ? -1.0 : t - first_cmd; };
  auto active = [&](double at, double t) {
    return at >= 0 && first_cmd >= 0 && since_first(t) >= at;
  };

  while (!stop.load()) {
    // Read commands until the next tick.
    for (;;) {
      const double t = now_s();
      if (t >= next) break;
      pollfd p{master_, POLLIN, 0};
      const int ms = static_cast<int>(std::ceil((next - t) * 1000.0));
      if (::poll(&p, 1, ms) <= 0 || !(p.revents & POLLIN)) continue;
      char buf[512];
      const ssize_t got = ::read(master_, buf, sizeof buf);
      if (got <= 0) continue;
      const double t_rx = now_s();
      pending.append(buf, static_cast<std::size_t>(got));
      for (;;) {
        const auto dollar = pending.find('$');
        if (dollar == std::string::npos) {
          if (!pending.empty()) ++sum.bad_commands;
          pending.clear();
          break;
        }
        if (dollar > 0) {
          ++sum.bad_commands;
          pending.erase(0, dollar);
        }
        if (pending.size() < arm::kEsconCommandLength) break;
        const auto cmd = arm::decode_escon_command(std::string_view(pending).substr(0, 9));
        if (!cmd) {
          ++sum.bad_commands;
          pending.erase(0, 1);
          continue;
        }
        const std::string text = pending.substr(0, 9);
        pending.erase(0, 9);
        if (first_cmd < 0) first_cmd = t_rx;
        applied = arm::decode_currents(o_.wiring, *cmd);
        if (applied[0] != 0 || applied[1] != 0) released = true;
        ++sum.commands;
        for (int j = 0; j < 2; ++j)
          sum.max_abs_current_A[j] = std::max(sum.max_abs_current_A[j], std::abs(applied[j]));
        sum.last_current_A = applied;
        if (cmd_log.f)
          std::fprintf(cmd_log.f, "%.6f,%s,%.6f,%.6f\n", since_first(t_rx), text.c_str(),
                       applied[0], applied[1]);
      }
    }
    const double t = now_s();
    next += o_.period_s;
    if (next < t) next = t + o_.period_s;  // we fell behind: skip, do not burst
    // The board's millisecond clock at this tick; a tick that came late by most of a period
    // (a loaded machine) must still be stamped after the previous one, as a microcontroller's is.
    board_ms = std::max(board_ms + 1, static_cast<long>(std::lround((t - start) * 1000.0)));

    // The arm: held until released, then the plant.
    if (released) plant.step(o_.period_s, applied);
    const ArmState s = released ? plant.state() : o_.initial;
    const auto w = released ? plant.averaged_motor_velocity_rad_s() : std::array<double, 2>{};
    const auto i = released ? plant.current_A() : std::array<double, 2>{};
    if (state_log.f && first_cmd >= 0)
      std::fprintf(state_log.f, "%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f\n", since_first(t),
                   s.theta_rad[0], s.theta_rad[1], s.dtheta_rad_s[0], s.dtheta_rad_s[1], i[0],
                   i[1]);
    sum.final_state = s;

    // The blocks, channel 1 then 2.
    if (active(o_.silence_at_s, t)) continue;
    std::string out;
    if (active(o_.garbage_at_s, t)) {
      out = "#\x01garbage \xff line\r\n";
    } else {
      std::array<arm::EsconChannelCounts, 2> ch{};
      for (int j = 0; j < 2; ++j) {
        const arm::JointWiring& wj = o_.wiring.joint[j];
        // ADC noise of noise_steps counts on each reading, before rounding.
        const double n = o_.noise_steps;
        const arm::EsconChannelCounts c = arm::encode_counts(
            wj, board_ms, s.theta_rad[j] + 0.296 * n * rng.normal() * std::numbers::pi / 180.0,
            w[j] + 0.6141814 * n * rng.normal(), i[j] + 0.005865 * n * rng.normal());
        ch[static_cast<std::size_t>(wj.channel - 1)] = c;
      }
      for (int k = 0; k < 2; ++k) {
        if (active(o_.dead_channel_at_s, t) && o_.dead_channel == k + 1) continue;
        out += arm::encode_escon_block(ch[static_cast<std::size_t>(k)]);
      }
    }
    const ssize_t wr = ::write(master_, out.data(), out.size());
    if (wr > 0) ++sum.blocks;
    if (o_.duration_s > 0 && t - start >= o_.duration_s) break;
  }
  if (cmd_log.f) std::fflush(cmd_log.f);
  return sum;
}

}  // namespace axo::ident
