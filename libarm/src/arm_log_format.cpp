#include "axo/arm/arm_log_format.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>

#include "axo/arm/stop_reason.hpp"

namespace axo::arm {

namespace {

constexpr int kCommonColumns = 8;
constexpr int joint_columns(int version) { return version >= 2 ? 14 : 13; }

void append_double(std::string& out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, r.ptr);
}

void append_int(std::string& out, long long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

const char* fault_name(std::uint8_t code) {
  return code < std::size(kStopReasonNames) ? kStopReasonNames[code] : "unknown";
}

const std::vector<std::string>& arm_log_columns(int version) {
  auto make = [](int v) {
    std::vector<std::string> c{
        "t_s", "tick", "mode", "fault", "enabled", "stale_emg", "human_torque_Nm", "tick_us"};
    for (const char* j : {"shoulder", "elbow"}) {
      for (const char* f :
           {"theta_rad", "dtheta_rad_s", "current_meas_A", "angle_counts", "velocity_counts",
            "current_counts", "theta_ref_rad", "dtheta_ref_rad_s", "ddtheta_ref_rad_s2",
            "integral_error_rad_s", "current_cmd_A", "pwm", "dir"})
        c.push_back(std::string(j) + "." + f);
      if (v >= 2) c.push_back(std::string(j) + ".on");
    }
    return c;
  };
  static const std::vector<std::string> v1 = make(1), v2 = make(2);
  return version == 1 ? v1 : v2;
}

std::string arm_log_header(int version) {
  std::string h(kArmLogMagicPrefix);
  h += std::to_string(version);
  h += '\n';
  const auto& cols = arm_log_columns(version);
  for (std::size_t i = 0; i < cols.size(); ++i) h += (i ? "," : "") + cols[i];
  h += '\n';
  return h;
}

void append_arm_log_row(const ArmLogRecord& r, std::string& out) {
  append_double(out, r.t_s);
  out += ',';
  append_int(out, r.tick);
  out += ',';
  out += to_string(r.mode);
  out += ',';
  out += fault_name(r.fault);
  out += r.enabled ? ",1" : ",0";
  out += r.stale_emg ? ",1," : ",0,";
  append_double(out, r.human_torque_Nm);
  out += ',';
  append_double(out, r.tick_us);
  for (const ArmLogJoint& j : r.joint) {
    for (double v : {j.theta_rad, j.dtheta_rad_s, j.current_meas_A}) {
      out += ',';
      append_double(out, v);
    }
    for (int v : {j.angle_counts, j.velocity_counts, j.current_counts}) {
      out += ',';
      append_int(out, v);
    }
    for (double v : {j.theta_ref_rad, j.dtheta_ref_rad_s, j.ddtheta_ref_rad_s2,
                     j.integral_error_rad_s, j.current_cmd_A}) {
      out += ',';
      append_double(out, v);
    }
    out += ',';
    append_int(out, j.pwm);
    out += ',';
    append_int(out, j.dir);
    out += j.on ? ",1" : ",0";
  }
  out += '\n';
}

namespace {

/// The row's comma-separated fields, each trimmed of spaces.
std::vector<std::string_view> split_fields(std::string_view s, std::size_t expected) {
  std::vector<std::string_view> f;
  f.reserve(expected);
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = s.find(',', start);
    std::string_view v = s.substr(start, comma == s.npos ? s.npos : comma - start);
    while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
    while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
    f.push_back(v);
    if (comma == s.npos) break;
    start = comma + 1;
  }
  return f;
}

/// Reads the fields of one row by column, keeping the first problem in words.
struct RowFields {
  const std::vector<std::string_view>& f;
  const std::vector<std::string>& cols;
  std::string why;

  bool fail(const std::string& problem) {
    why = problem;
    return false;
  }
  template <class T>
  bool number(std::size_t i, T& out) const {
    const auto res = std::from_chars(f[i].data(), f[i].data() + f[i].size(), out);
    return !f[i].empty() && res.ec == std::errc() && res.ptr == f[i].data() + f[i].size();
  }
  bool real(std::size_t i, double& out) {
    return number(i, out) || fail("column '" + cols[i] + "': not a number");
  }
  /// An integer in [lo, hi]; `expected` says what the column holds.
  bool integer(std::size_t i, long long lo, long long hi, const std::string& expected, int& out) {
    long long v = 0;
    if (!number(i, v) || v < lo || v > hi) return fail("column '" + cols[i] + "': " + expected);
    out = static_cast<int>(v);
    return true;
  }
  bool flag(std::size_t i, bool& out) {
    if (f[i] != "0" && f[i] != "1") return fail("column '" + cols[i] + "': expected 0 or 1");
    out = f[i] == "1";
    return true;
  }
};

bool read_common_columns(RowFields& in, ArmLogRecord& r) {
  long long v = 0;
  if (!in.real(0, r.t_s)) return false;
  if (!in.number(1, v)) return in.fail("column 'tick': not an integer");
  r.tick = v;
  if (!parse_arm_mode(in.f[2], r.mode))
    return in.fail("column 'mode': unknown mode '" + std::string(in.f[2]) + "'");
  bool found = false;
  for (std::size_t k = 0; k < std::size(kStopReasonNames); ++k)
    if (in.f[3] == kStopReasonNames[k]) {
      r.fault = static_cast<std::uint8_t>(k);
      found = true;
    }
  if (!found) return in.fail("column 'fault': unknown fault '" + std::string(in.f[3]) + "'");
  return in.flag(4, r.enabled) && in.flag(5, r.stale_emg) && in.real(6, r.human_torque_Nm) &&
         in.real(7, r.tick_us);
}

/// One joint's columns from `b`; a version 1 log has no `on` column (the row's enable then).
bool read_joint_columns(RowFields& in, std::size_t b, int version, bool enabled, ArmLogJoint& o) {
  double* d1[3] = {&o.theta_rad, &o.dtheta_rad_s, &o.current_meas_A};
  for (std::size_t k = 0; k < 3; ++k)
    if (!in.real(b + k, *d1[k])) return false;
  int* i1[3] = {&o.angle_counts, &o.velocity_counts, &o.current_counts};
  for (std::size_t k = 0; k < 3; ++k)
    if (!in.integer(b + 3 + k, -1, 1023, "expected an ADC count or -1", *i1[k])) return false;
  double* d2[5] = {&o.theta_ref_rad, &o.dtheta_ref_rad_s, &o.ddtheta_ref_rad_s2,
                   &o.integral_error_rad_s, &o.current_cmd_A};
  for (std::size_t k = 0; k < 5; ++k)
    if (!in.real(b + 6 + k, *d2[k])) return false;
  if (!in.integer(b + 11, 0, 255, "expected 0-255", o.pwm)) return false;
  if (!in.integer(b + 12, 0, 1, "expected 0 or 1", o.dir)) return false;
  if (version < 2) {
    o.on = enabled ? 1 : 0;
    return true;
  }
  bool on = false;
  if (!in.flag(b + 13, on)) return false;
  o.on = on ? 1 : 0;
  return true;
}

}  // namespace

bool parse_arm_log_row(std::string_view s, ArmLogRecord& r, std::string* error, int version) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  const auto& cols = arm_log_columns(version);
  const std::size_t kJointColumns = static_cast<std::size_t>(joint_columns(version));
  const std::vector<std::string_view> f = split_fields(s, cols.size());
  RowFields in{f, cols, {}};
  bool ok = f.size() == cols.size() || in.fail("expected " + std::to_string(cols.size()) +
                                               " fields, found " + std::to_string(f.size()));
  ok = ok && read_common_columns(in, r);
  for (std::size_t j = 0; ok && j < 2; ++j)
    ok = read_joint_columns(in, kCommonColumns + kJointColumns * j, version, r.enabled, r.joint[j]);
  if (!ok && error) *error = in.why;
  return ok;
}

}  // namespace axo::arm
