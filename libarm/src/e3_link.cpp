#include "axo/arm/e3_link.hpp"

#include <chrono>
#include <cmath>

#include "axo/arm/e3_protocol.hpp"
#include "axo/arm/monotonic_deadline.hpp"

namespace axo::arm {

E3Link::E3Link(const SerialSpec& spec) : spec_(spec), port_(spec.device, spec.baud) {
  ::clock_gettime(CLOCK_MONOTONIC, &next_poll_);
}

std::string E3Link::describe() const {
  return "thesis real-time core (e3 reference link) on " + spec_.device + " at " +
         std::to_string(spec_.baud) + " baud";
}

ArmLink::Wait E3Link::wait(LinkSample& out, double timeout_s, std::string& error) {
  using clock = std::chrono::steady_clock;
  ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_poll_, nullptr);
  add_nanoseconds(next_poll_, 10000000L);
  const auto deadline =
      clock::now() + std::chrono::microseconds(static_cast<long>(std::max(0.0, timeout_s) * 1e6));
  try {
    port_.write_all(kE3Request);
  } catch (const SerialError& e) {
    error = e.what();
    return Wait::failed;
  }
  char buf[256];
  for (;;) {
    const auto now = clock::now();
    if (now >= deadline) return Wait::timeout;
    const int ms = static_cast<int>(
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - now).count() / 1000 + 1);
    std::size_t got = 0;
    try {
      got = port_.read_some(buf, sizeof buf, ms);
    } catch (const SerialError& e) {
      error = e.what();
      return Wait::failed;
    }
    for (std::size_t i = 0; i < got; ++i) {
      if (buf[i] != '\n') {
        if (line_len_ < line_.size()) line_[line_len_++] = buf[i];
        continue;
      }
      ++lines_;
      std::string why;
      const auto m = parse_e3_measurement(std::string_view(line_.data(), line_len_), &why);
      line_len_ = 0;
      if (!m) {
        error = spec_.device + ": line " + std::to_string(lines_) + ": " + why;
        return Wait::malformed;
      }
      out.time_s = static_cast<double>(m->time_ms) * 1e-3;
      for (int j = 0; j < 2; ++j) {
        out.joint[j] = {m->joint[j].theta_rad, m->joint[j].dtheta_rad_s, m->joint[j].current_A};
        out.counts[j] = {-1, -1, -1};
        last_pwm_[j] = m->joint[j].pwm;
        last_dir_[j] = m->joint[j].dir;
        last_current_[j] = m->joint[j].current_A;
      }
      return Wait::sample;
    }
  }
}

LinkEcho E3Link::send(const LinkCommand& c) {
  const CommandWindow window;  // after a fatal signal only the stop goes out
  port_.write_all(window.open ? encode_e3_reference(c.theta_ref_rad, c.dtheta_ref_rad_s)
                              : std::string(kE3Stop));
  LinkEcho e;
  e.on = {1, 1};  // the core drives both joints until `S`
  e.pwm = last_pwm_;
  e.dir = last_dir_;
  e.current_A = last_current_;  // what the core last reported
  return e;
}

bool E3Link::send_zero() noexcept { return port_.try_write_all(kE3Stop); }

}  // namespace axo::arm
