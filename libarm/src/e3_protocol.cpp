#include "axo/arm/e3_protocol.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace axo::arm {

// Truncated toward zero as the authors' program did, after a nudge of 1e-6 counts away from zero so
// that a value read from such a row (0.29 = 28.999... x 100 in binary) writes back the same digits.
long e3_scaled(double v) {
  return static_cast<long>(std::trunc(v * 100.0 + std::copysign(1e-6, v)));
}

namespace {

void append_value(std::string& out, double v) {
  const long s = e3_scaled(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%03ld", s < 0 ? "-" : "", std::labs(s));
  out += buf;
}

}  // namespace

std::string encode_e3_reference(const std::array<double, 2>& theta,
                                const std::array<double, 2>& dtheta) {
  std::string out = "R";
  append_value(out, theta[0]);
  out += ',';
  append_value(out, theta[1]);
  out += ',';
  append_value(out, dtheta[0]);
  out += ',';
  append_value(out, dtheta[1]);
  out += ",E";
  return out;
}

std::string encode_e3_row(const E3Measurement& m) {
  std::string out = std::to_string(m.time_ms);
  for (const E3JointState& j : m.joint) {
    for (long v :
         {static_cast<long>(j.id), e3_scaled(j.theta_ref_rad), e3_scaled(j.dtheta_ref_rad_s),
          e3_scaled(j.integral_error_rad_s), e3_scaled(j.theta_rad), e3_scaled(j.dtheta_rad_s),
          e3_scaled(j.current_A), static_cast<long>(j.pwm), static_cast<long>(j.dir)})
      out += "," + std::to_string(v);
  }
  return out;
}

std::optional<E3Measurement> parse_e3_measurement(std::string_view s, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<E3Measurement> {
    if (error) *error = why;
    return std::nullopt;
  };
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n' || s.back() == ' '))
    s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  if (s.size() >= 2 && (s[0] == '$' || s[0] == 'S') && s[1] == ',') s.remove_prefix(2);
  long f[19];
  std::size_t n = 0, start = 0;
  for (;;) {
    const std::size_t comma = s.find(',', start);
    std::string_view field = s.substr(start, comma == s.npos ? s.npos : comma - start);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
    if (n == 19) return fail("more than 19 fields");
    const auto r = std::from_chars(field.data(), field.data() + field.size(), f[n]);
    if (field.empty() || r.ec != std::errc() || r.ptr != field.data() + field.size())
      return fail("field " + std::to_string(n + 1) + " is not an integer");
    ++n;
    if (comma == s.npos) break;
    start = comma + 1;
  }
  if (n != 19) return fail("expected 19 integer fields, found " + std::to_string(n));
  E3Measurement m;
  m.time_ms = f[0];
  for (int j = 0; j < 2; ++j) {
    const long* b = f + 1 + 9 * j;
    E3JointState& o = m.joint[j];
    o.id = static_cast<int>(b[0]);
    o.theta_ref_rad = b[1] / 100.0;
    o.dtheta_ref_rad_s = b[2] / 100.0;
    o.integral_error_rad_s = b[3] / 100.0;
    o.theta_rad = b[4] / 100.0;
    o.dtheta_rad_s = b[5] / 100.0;
    o.current_A = b[6] / 100.0;
    o.pwm = static_cast<int>(b[7]);
    o.dir = static_cast<int>(b[8]);
    if (o.id != j)
      return fail("joint id " + std::to_string(o.id) + " where " + std::to_string(j) + " (" +
                  (j == 0 ? "shoulder" : "elbow") + ") was expected");
  }
  return m;
}

}  // namespace axo::arm
