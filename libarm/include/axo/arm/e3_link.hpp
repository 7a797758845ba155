// ArmLink to the thesis's real-time core (`docs/reference/formats.md#controller-logs`, thesis
// appendix E.3): every 10 ms a measurement request `M` and its answer line, then the references
// `R...,E`; `S` stops the drivers. The core runs its own computed torque with its own compiled-in
// model, so through this link only axo-arm's task and high levels run (references, admittance, the
// estimator): the arm pack's parameters cannot reach that core, and axo-arm says so when it starts.
#pragma once

#include <time.h>

#include <array>
#include <string>

#include "axo/arm/arm_link.hpp"
#include "axo/arm/e3_protocol.hpp"
#include "axo/arm/serial_port.hpp"

namespace axo::arm {

class E3Link final : public ArmLink {
 public:
  explicit E3Link(const SerialSpec& spec);
  std::string describe() const override;
  double period_s() const override { return 0.010; }
  bool runs_low_level() const override { return false; }
  Wait wait(LinkSample& out, double timeout_s, std::string& error) override;
  LinkEcho send(const LinkCommand& c) override;
  bool send_zero() noexcept override;
  ZeroFrame zero_frame() const override { return ZeroFrame::of(port_.fd(), kE3Stop); }

 private:
  SerialSpec spec_;
  SerialPort port_;
  timespec next_poll_{};
  std::array<char, 256> line_{};
  std::size_t line_len_{0};
  long lines_{0};
  std::array<int, 2> last_pwm_{}, last_dir_{};
  std::array<double, 2> last_current_{};
};

}  // namespace axo::arm
