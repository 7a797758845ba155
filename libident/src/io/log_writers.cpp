#include "axo/ident/io/log_writers.hpp"

#include <charconv>

namespace axo::ident {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos && s != "nan" && s != "inf") s += ".0";
  return s;
}

std::string motor_log_text(const MotorLogRows& rows) {
  std::string out = "time,angle,velocity,current\n";
  out.reserve(rows.time_ms.size() * 32);
  for (std::size_t k = 0; k < rows.time_ms.size(); ++k) {
    out += std::to_string(rows.time_ms[k]);
    out += ',';
    out += shortest(rows.angle[k]);
    out += ',';
    out += shortest(rows.velocity_rad_s[k]);
    out += ',';
    out += shortest(rows.current_A[k]);
    out += '\n';
  }
  return out;
}

std::string input_log_text(const std::vector<std::array<DriverCommand, 2>>& rows) {
  std::string out = "on1,dir1,pwm1,on2,dir2,pwm2\n";
  for (const auto& r : rows) {
    for (int ch = 0; ch < 2; ++ch) {
      out += r[ch].enabled ? "1," : "0,";
      out += r[ch].positive ? "1.0," : "0.0,";
      out += shortest(r[ch].pwm);
      out += ch == 0 ? ',' : '\n';
    }
  }
  return out;
}

}  // namespace axo::ident
