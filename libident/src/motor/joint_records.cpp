#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/motor/current_reconstruction.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/log_intake.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/models/current_monitor.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/nmse.hpp"
#include "motor/ceres_stop.hpp"
#include "optim/ceres_statistics.hpp"

namespace axo::ident {

namespace {
/// The fewest rows a record must keep to be fitted.
constexpr std::size_t kMinRows = 50;
}  // namespace

LogSelection parse_log_selection(const std::string& text) {
  LogSelection s;
  const auto at = text.rfind('@');
  if (at == std::string::npos) {
    s.path = text;
    return s;
  }
  s.path = text.substr(0, at);
  const std::string range = text.substr(at + 1);
  const auto colon = range.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument("'" + text + "': expected PATH@START:END (seconds)");
  try {
    const std::string a = range.substr(0, colon), b = range.substr(colon + 1);
    if (!a.empty()) s.start_s = std::stod(a);
    if (!b.empty()) s.end_s = std::stod(b);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "': START and END must be numbers of seconds");
  }
  if (!(s.end_s > s.start_s) || s.start_s < 0)
    throw std::invalid_argument("'" + text + "': need 0 <= START < END");
  return s;
}

std::vector<double> JointFitRecord::motor_current(double tau_s) const {
  return tau_s == 0.0 ? current_A : motor_current_A(current_A, current_rate_A_s, tau_s);
}

namespace {

void refuse_unconnected(const MotorLog& log) {
  if (looks_unconnected(log))
    throw InputError(log.path, 0,
                     "this channel looks unconnected (angle still while the velocity floats): "
                     "use the tested joint's motor1 log");
}

std::string window_text(double a, double b) {
  char buf[64];
  if (std::isfinite(b))
    std::snprintf(buf, sizeof buf, "@%g:%g", a, b);
  else
    std::snprintf(buf, sizeof buf, "@%g:", a);
  return buf;
}

/// Rows in [start_s, end_s] (seconds from the first row) after the idle rows, with `zero`
/// subtracted from the velocity.
JointFitRecord record_of(const MotorLog& log, const MotorFitConfig& config, double zero,
                         double start_s, double end_s, const std::string& name) {
  JointFitRecord r;
  r.path = log.path;
  r.name = name;
  r.velocity_zero_rad_s = zero;
  for (std::size_t k = config.skip_first_rows; k < log.size(); ++k) {
    const double t = log.time_s[k] - log.time_s[0];
    if (t < start_s || t > end_s) continue;
    r.time_s.push_back(log.time_s[k]);
    r.current_A.push_back(log.current_A[k]);
    r.velocity_rad_s.push_back(log.velocity_motor_rad_s[k] - zero);
  }
  r.current_rate_A_s = current_rate_A_s(r.time_s, r.current_A);
  return r;
}

std::string findings_summary(const LogScreening& s) {
  std::string out;
  for (const auto& f : s.findings)
    if (f.excludes_velocity) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s%s %.1f-%.1f s", out.empty() ? "" : "; ", to_string(f.kind),
                    f.start_s, f.end_s);
      out += buf;
    }
  return out;
}

}  // namespace

JointFitRecord prepare_joint_record(const MotorLog& log, models::JointId joint,
                                    const MotorFitConfig& config, double start_s, double end_s) {
  refuse_unconnected(log);
  if (log.size() < config.skip_first_rows + kMinRows)
    throw InputError(log.path, 0,
                     "only " + std::to_string(log.size()) + " rows: too short to fit (need " +
                         std::to_string(config.skip_first_rows + kMinRows) + ")");
  std::string name = std::filesystem::path(log.path).filename().string();
  if (start_s > 0 || std::isfinite(end_s)) name += window_text(start_s, end_s);
  const VelocityZero zero = estimate_velocity_zero(log, config, joint, start_s, end_s);
  JointFitRecord r = record_of(log, config, zero.rad_s, start_s, end_s, name);
  if (r.time_s.size() < kMinRows)
    throw InputError(log.path, 0,
                     "only " + std::to_string(r.time_s.size()) +
                         " rows in the selected window: too "
                         "short to fit (need " +
                         std::to_string(kMinRows) + ")");
  return r;
}

PreparedLog prepare_joint_log(const std::string& argument, models::JointId joint,
                              const MotorFitConfig& config, LogRole role) {
  const LogSelection sel = parse_log_selection(argument);
  const MotorLog log = read_motor_log(sel.path, AngleUnitChoice::detect);
  refuse_unconnected(log);
  if (log.size() < config.skip_first_rows + kMinRows)
    throw InputError(log.path, 0,
                     "only " + std::to_string(log.size()) + " rows: too short to fit (need " +
                         std::to_string(config.skip_first_rows + kMinRows) + ")");
  PreparedLog out;
  out.screening = screen_motor_log(log, joint, config, sel.start_s, sel.end_s);
  const LogScreening& sc = out.screening;
  const std::string file = std::filesystem::path(log.path).filename().string();
  const bool whole = sc.usable.size() == 1 && sc.excluded_s == 0.0;
  if (role == LogRole::validation &&
      sc.excluded_fraction() > config.screening.validation_max_flagged_fraction) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%.0f %% of this validation log is flagged by the screening (more than %.0f %%): "
                  "not scored (",
                  100.0 * sc.excluded_fraction(),
                  100.0 * config.screening.validation_max_flagged_fraction);
    throw UnusableLog(
        log.path,
        buf + findings_summary(sc) + "); give --no-screen to score it anyway, or leave it out", sc);
  }
  for (const auto& [a, b] : sc.usable) {
    const bool window = sel.start_s > 0 || std::isfinite(sel.end_s);
    const std::string name =
        whole ? file + (window ? window_text(sel.start_s, sel.end_s) : "")
              : file + window_text(std::floor(a * 100) / 100, std::ceil(b * 100) / 100);
    JointFitRecord r = record_of(log, config, sc.velocity_zero.rad_s, a, b, name);
    if (r.time_s.size() >= kMinRows) out.records.push_back(std::move(r));
  }
  if (out.records.empty())
    throw UnusableLog(log.path,
                      "nothing left to " + std::string(role == LogRole::fit ? "fit" : "score") +
                          " after the screening (" + findings_summary(sc) +
                          "); give --no-screen to use it anyway, or leave it out",
                      sc);
  return out;
}

std::vector<JointFitRecord> records_of(const std::vector<PreparedLog>& logs) {
  std::vector<JointFitRecord> out;
  for (const auto& l : logs) out.insert(out.end(), l.records.begin(), l.records.end());
  return out;
}

}  // namespace axo::ident
