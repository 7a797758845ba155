#include "axo/ident/io/controller_log.hpp"

#include <fstream>
#include <sstream>

#include "axo/arm/e3_protocol.hpp"
#include "axo/ident/io/input_error.hpp"

namespace axo::ident {

namespace {

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

void add_row(ControllerLog& log, long line, double t,
             const std::array<ControllerJointSample, 2>& s) {
  if (!log.time_s.empty() && !(t > log.time_s.back()))
    throw InputError(log.path, line,
                     "time " + std::to_string(t) + " s does not increase (previous row " +
                         std::to_string(log.time_s.back()) + " s)");
  log.line.push_back(line);
  log.time_s.push_back(t);
  log.joint.push_back(s);
}

}  // namespace

ControllerLog read_controller_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open");
  ControllerLog log;
  log.path = path;
  std::string text;
  long n = 0;
  bool own = false;
  int version = arm::kArmLogVersion;
  while (std::getline(in, text)) {
    ++n;
    const std::string s = trimmed(text);
    if (n == 1 && s.rfind(arm::kArmLogMagicPrefix, 0) == 0) {
      const std::string v = s.substr(arm::kArmLogMagicPrefix.size());
      if (v != "1" && v != "2")
        throw InputError(
            path, n,
            "unknown axo-arm log version '" + s + "' (this reader knows versions 1 and 2)");
      version = v == "1" ? 1 : 2;
      own = true;
      log.format = ControllerLogFormat::axo_arm;
      continue;
    }
    if (own && n == 2) {
      const std::string header = arm::arm_log_header(version);
      if (s + "\n" != header.substr(header.find('\n') + 1))
        throw InputError(path, n,
                         "expected the column header of axo-arm-log " + std::to_string(version));
      continue;
    }
    if (s.empty()) continue;
    if (own) {
      if (s[0] == '#') {
        log.events.push_back(s.substr(s.size() > 1 && s[1] == ' ' ? 2 : 1));
        continue;
      }
      arm::ArmLogRecord r;
      std::string why;
      if (!arm::parse_arm_log_row(s, r, &why, version)) throw InputError(path, n, why);
      std::array<ControllerJointSample, 2> js{};
      for (int j = 0; j < 2; ++j) {
        const arm::ArmLogJoint& a = r.joint[j];
        js[j] = {j,           a.theta_ref_rad, a.dtheta_ref_rad_s, a.integral_error_rad_s,
                 a.theta_rad, a.dtheta_rad_s,  a.current_cmd_A,    static_cast<double>(a.pwm),
                 a.dir};
      }
      add_row(log, n, r.t_s, js);
      log.records.push_back(r);
      continue;
    }
    std::string why;
    const auto m = arm::parse_e3_measurement(s, &why);
    if (!m) throw InputError(path, n, why);
    std::array<ControllerJointSample, 2> js{};
    for (int j = 0; j < 2; ++j) {
      const arm::E3JointState& e = m->joint[j];
      if (e.pwm < 0 || e.pwm > 255)
        throw InputError(path, n,
                         std::string(j ? "elbow" : "shoulder") + " pwm " + std::to_string(e.pwm) +
                             " outside 0-255 (8-bit PWM)");
      if (e.dir != 0 && e.dir != 1)
        throw InputError(path, n,
                         std::string(j ? "elbow" : "shoulder") + " dir " + std::to_string(e.dir) +
                             " is not 0 or 1");
      js[j] = {e.id,        e.theta_ref_rad, e.dtheta_ref_rad_s, e.integral_error_rad_s,
               e.theta_rad, e.dtheta_rad_s,  e.current_A,        static_cast<double>(e.pwm),
               e.dir};
    }
    add_row(log, n, static_cast<double>(m->time_ms) * 1e-3, js);
  }
  if (log.time_s.empty())
    throw InputError(path, n == 0 ? 1 : n, n == 0 ? "empty file" : "no measurement rows");
  return log;
}

}  // namespace axo::ident
