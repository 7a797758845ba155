#include "axo/ident/io/log_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <set>

namespace axo::ident {

SeriesStats series_stats(const std::vector<double>& x) {
  SeriesStats s;
  if (x.empty()) return s;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  s.min = *lo;
  s.max = *hi;
  std::vector<double> v(x);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  s.quantum = INFINITY;
  for (std::size_t k = 1; k < v.size(); ++k) s.quantum = std::min(s.quantum, v[k] - v[k - 1]);
  if (!std::isfinite(s.quantum)) s.quantum = 0.0;
  return s;
}

MotorLogStats motor_log_stats(const MotorLog& log) {
  MotorLogStats s;
  s.rows = log.size();
  if (log.size() >= 2) s.duration_s = log.time_s.back() - log.time_s.front();
  std::vector<double> dt;
  for (std::size_t k = 2; k < log.size(); ++k) dt.push_back(log.time_s[k] - log.time_s[k - 1]);
  if (!dt.empty()) {
    std::sort(dt.begin(), dt.end());
    s.min_interval_s = dt.front();
    s.max_interval_s = dt.back();
    s.median_interval_s = dt[dt.size() / 2];
  }
  s.angle_joint_rad = series_stats(log.angle_joint_rad);
  s.velocity_motor_rad_s = series_stats(log.velocity_motor_rad_s);
  s.current_A = series_stats(log.current_A);
  return s;
}

std::string summarize(const MotorLog& log) {
  const MotorLogStats s = motor_log_stats(log);
  const double rate = s.duration_s > 0 ? static_cast<double>(s.rows - 1) / s.duration_s : 0.0;
  const double to_deg = 180.0 / std::numbers::pi;
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "%s: %zu rows, %.1f s, %.1f Hz (dt %.0f..%.0f ms, median %.0f), angle %.1f..%.1f deg "
      "(%s%s), velocity %.1f..%.1f rad/s, current %.3f..%.3f A%s",
      std::filesystem::path(log.path).filename().c_str(), s.rows, s.duration_s, rate,
      s.min_interval_s * 1e3, s.max_interval_s * 1e3, s.median_interval_s * 1e3,
      s.angle_joint_rad.min * to_deg, s.angle_joint_rad.max * to_deg,
      log.angle_unit_detected ? "detected " : "", to_string(log.angle_unit),
      s.velocity_motor_rad_s.min, s.velocity_motor_rad_s.max, s.current_A.min, s.current_A.max,
      looks_unconnected(log) ? "  [UNCONNECTED INPUT: angle still while velocity floats]" : "");
  return buf;
}

std::string summarize(const InputLog& log) {
  std::size_t on[2] = {0, 0};
  double pwm_max[2] = {0, 0};
  for (const auto& row : log.command)
    for (int ch = 0; ch < 2; ++ch) {
      on[ch] += row[ch].enabled ? 1 : 0;
      pwm_max[ch] = std::max(pwm_max[ch], row[ch].pwm);
    }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s: %zu rows, channel 1 enabled in %zu (PWM up to %.0f), channel 2 enabled in %zu "
                "(PWM up to %.0f)",
                std::filesystem::path(log.path).filename().c_str(), log.size(), on[0], pwm_max[0],
                on[1], pwm_max[1]);
  return buf;
}

}  // namespace axo::ident
