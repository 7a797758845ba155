#include "axo/arm/escon_link.hpp"

#include <algorithm>
#include <cmath>

#include "axo/runtime/safety_limits.hpp"

namespace axo::arm {

EsconLink::EsconLink(const SerialSpec& spec, ArmLinkConfig config, std::array<double, 2> gear)
    : spec_(spec), config_(config), gear_(gear), port_(spec.device, spec.baud) {}

std::string EsconLink::describe() const {
  return "ESCON logger board (" + std::string(to_string(config_.firmware)) + " firmware) on " +
         spec_.device + " at " + std::to_string(spec_.baud) + " baud (shoulder = channel " +
         std::to_string(config_.joint[0].channel) + ", elbow = channel " +
         std::to_string(config_.joint[1].channel) + ")";
}

void EsconLink::send_start_command(const char* why) {
  const std::string disable = encode_escon_command(kEsconDisable, config_.firmware);
  const bool ok = port_.try_write_all(disable);
  last_start_command_ = clock::now();
  notes_.push_back(std::string("board: ") + why + "; disabling command " + disable +
                   (ok ? " sent again" : " could not be written"));
}

bool EsconLink::take_note(std::string& out) {
  if (notes_.empty()) return false;
  out = std::move(notes_.front());
  notes_.pop_front();
  return true;
}

ArmLink::Wait EsconLink::wait(LinkSample& out, double timeout_s, std::string& error) {
  const auto deadline =
      clock::now() + std::chrono::microseconds(static_cast<long>(std::max(0.0, timeout_s) * 1e6));
  bool looked_after_deadline = false;
  for (;;) {
    while (buf_pos_ < buf_len_) {
      const EsconStreamParser::Event e = parser_.feed(buf_[buf_pos_++]);
      if (e.kind == EsconStreamParser::Event::Kind::error) {
        error = spec_.device + ": " + e.error;
        return Wait::malformed;
      }
      if (e.kind == EsconStreamParser::Event::Kind::text) {
        // Before the first sample: the boot banner means the board has just started, and what
        // was sent while it booted is lost; anything else is skipped and said.
        const bool banner = e.error.find(kEsconBootBanner) != std::string::npos;
        notes_.push_back("board: skipped before its first measurement: " + e.error);
        if (banner) send_start_command("it has booted");
        continue;
      }
      if (e.kind == EsconStreamParser::Event::Kind::sample) {
        out.time_s = static_cast<double>(e.sample.time_ms) * 1e-3;
        for (int j = 0; j < 2; ++j) {
          const EsconChannelCounts& c = e.sample.channel[config_.joint[j].channel - 1];
          out.joint[j] = convert_counts(config_.joint[j], c, gear_[j]);
          out.counts[j] = {c.angle, c.velocity, c.current};
        }
        return Wait::sample;
      }
    }
    const auto now = clock::now();
    if (!parser_.synchronised() &&
        now - last_start_command_ > std::chrono::duration<double>(kRestartInterval_s))
      send_start_command("no measurement yet");
    // Past the deadline, one last look at what the device already holds (a tick that ran long
    // must not call silence on a block that is waiting in the buffer); then it is a timeout.
    if (now >= deadline && looked_after_deadline) return Wait::timeout;
    if (now >= deadline) looked_after_deadline = true;
    const int ms =
        now >= deadline
            ? 0
            : static_cast<int>(
                  std::chrono::duration_cast<std::chrono::microseconds>(deadline - now).count() /
                      1000 +
                  1);
    try {
      buf_len_ = port_.read_some(buf_.data(), buf_.size(), ms);
      buf_pos_ = 0;
    } catch (const SerialError& e) {
      error = e.what();
      return Wait::failed;
    }
  }
}

LinkEcho EsconLink::send(const LinkCommand& c) {
  const std::array<double, 2> i = runtime::clamp_to_driver_limits(c.current_A);
  const CommandWindow window;  // after a fatal signal only the disabling command goes out
  const EsconCommand cmd =
      window.open ? encode_currents(config_, i, c.enable) : EsconCommand(kEsconDisable);
  port_.write_all(encode_escon_command(cmd, config_.firmware));
  LinkEcho echo;
  echo.current_A = decode_currents(config_, cmd);
  for (int j = 0; j < 2; ++j) {
    const int ch = config_.joint[j].channel - 1;
    echo.on[j] = cmd.on[ch];
    echo.pwm[j] = cmd.pwm[ch];
    echo.dir[j] = cmd.dir[ch];
  }
  return echo;
}

bool EsconLink::send_zero() noexcept {
  // Before the first sample this is also the command that starts the board measuring.
  if (!parser_.synchronised()) last_start_command_ = clock::now();
  return port_.try_write_all(encode_escon_command(kEsconDisable, config_.firmware));
}

}  // namespace axo::arm
