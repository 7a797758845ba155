#include "axo/arm/escon_link.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "axo/runtime/safety_limits.hpp"

namespace axo::arm {

EsconLink::EsconLink(const SerialSpec& spec, ArmLinkConfig config, std::array<double, 2> gear)
    : spec_(spec), config_(config), gear_(gear), port_(spec.device, spec.baud) {}

std::string EsconLink::describe() const {
  return "ESCON logger board on " + spec_.device + " at " + std::to_string(spec_.baud) +
         " baud (shoulder = channel " + std::to_string(config_.joint[0].channel) +
         ", elbow = channel " + std::to_string(config_.joint[1].channel) + ")";
}

ArmLink::Wait EsconLink::wait(LinkSample& out, double timeout_s, std::string& error) {
  using clock = std::chrono::steady_clock;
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
    // Past the deadline, one last look at what the device already holds (a tick that ran long
    // must not call silence on a block that is waiting in the buffer); then it is a timeout.
    const auto now = clock::now();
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
  const EsconCommand cmd = encode_currents(config_, i);
  port_.write_all(encode_escon_command(cmd));
  LinkEcho echo;
  echo.current_A = decode_currents(config_, cmd);
  for (int j = 0; j < 2; ++j) {
    echo.pwm[j] = cmd.pwm[config_.joint[j].channel - 1];
    echo.dir[j] = cmd.dir[config_.joint[j].channel - 1];
  }
  return echo;
}

bool EsconLink::send_zero() noexcept {
  return port_.try_write_all(encode_escon_command(zero_command()));
}

}  // namespace axo::arm
