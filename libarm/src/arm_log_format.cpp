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

bool parse_arm_log_row(std::string_view s, ArmLogRecord& r, std::string* error, int version) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  const auto& cols = arm_log_columns(version);
  const std::size_t kJointColumns = static_cast<std::size_t>(joint_columns(version));
  std::vector<std::string_view> f;
  f.reserve(cols.size());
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
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (f.size() != cols.size())
    return fail("expected " + std::to_string(cols.size()) + " fields, found " +
                std::to_string(f.size()));
  auto dbl = [&](std::size_t i, double& out) {
    const auto res = std::from_chars(f[i].data(), f[i].data() + f[i].size(), out);
    return !f[i].empty() && res.ec == std::errc() && res.ptr == f[i].data() + f[i].size();
  };
  auto lng = [&](std::size_t i, long long& out) {
    const auto res = std::from_chars(f[i].data(), f[i].data() + f[i].size(), out);
    return !f[i].empty() && res.ec == std::errc() && res.ptr == f[i].data() + f[i].size();
  };
  long long v = 0;
  if (!dbl(0, r.t_s)) return fail("column '" + cols[0] + "': not a number");
  if (!lng(1, v)) return fail("column 'tick': not an integer");
  r.tick = v;
  bool found = parse_arm_mode(f[2], r.mode);
  if (!found) return fail("column 'mode': unknown mode '" + std::string(f[2]) + "'");
  found = false;
  for (std::size_t k = 0; k < std::size(kStopReasonNames); ++k)
    if (f[3] == kStopReasonNames[k]) {
      r.fault = static_cast<std::uint8_t>(k);
      found = true;
    }
  if (!found) return fail("column 'fault': unknown fault '" + std::string(f[3]) + "'");
  for (std::size_t i : {std::size_t{4}, std::size_t{5}}) {
    if (f[i] != "0" && f[i] != "1") return fail("column '" + cols[i] + "': expected 0 or 1");
  }
  r.enabled = f[4] == "1";
  r.stale_emg = f[5] == "1";
  if (!dbl(6, r.human_torque_Nm)) return fail("column 'human_torque_Nm': not a number");
  if (!dbl(7, r.tick_us)) return fail("column 'tick_us': not a number");
  for (std::size_t j = 0; j < 2; ++j) {
    const std::size_t b = kCommonColumns + kJointColumns * j;
    ArmLogJoint& o = r.joint[j];
    double* d1[3] = {&o.theta_rad, &o.dtheta_rad_s, &o.current_meas_A};
    for (std::size_t k = 0; k < 3; ++k)
      if (!dbl(b + k, *d1[k])) return fail("column '" + cols[b + k] + "': not a number");
    int* i1[3] = {&o.angle_counts, &o.velocity_counts, &o.current_counts};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!lng(b + 3 + k, v) || v < -1 || v > 1023)
        return fail("column '" + cols[b + 3 + k] + "': expected an ADC count or -1");
      *i1[k] = static_cast<int>(v);
    }
    double* d2[5] = {&o.theta_ref_rad, &o.dtheta_ref_rad_s, &o.ddtheta_ref_rad_s2,
                     &o.integral_error_rad_s, &o.current_cmd_A};
    for (std::size_t k = 0; k < 5; ++k)
      if (!dbl(b + 6 + k, *d2[k])) return fail("column '" + cols[b + 6 + k] + "': not a number");
    if (!lng(b + 11, v) || v < 0 || v > 255)
      return fail("column '" + cols[b + 11] + "': expected 0-255");
    o.pwm = static_cast<int>(v);
    if (!lng(b + 12, v) || v < 0 || v > 1)
      return fail("column '" + cols[b + 12] + "': expected 0 or 1");
    o.dir = static_cast<int>(v);
    if (version < 2) {
      o.on = r.enabled ? 1 : 0;
    } else {
      if (f[b + 13] != "0" && f[b + 13] != "1")
        return fail("column '" + cols[b + 13] + "': expected 0 or 1");
      o.on = f[b + 13] == "1" ? 1 : 0;
    }
  }
  return true;
}

}  // namespace axo::arm
