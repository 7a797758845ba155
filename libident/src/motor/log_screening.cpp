#include "axo/ident/motor/log_screening.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "axo/ident/sim/measurement_model.hpp"
#include "axo/models/reference_values.hpp"

namespace axo::ident {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

template <class... A>
std::string fmt(const char* f, A... a) {
  char buf[400];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

/// Row indices of the log offered for screening: after the idle rows, inside the window.
std::vector<std::size_t> offered_rows(const MotorLog& log, const MotorFitConfig& config,
                                      double start_s, double end_s) {
  std::vector<std::size_t> rows;
  for (std::size_t k = config.skip_first_rows; k < log.size(); ++k) {
    const double t = log.time_s[k] - log.time_s[0];
    if (t >= start_s && t <= end_s) rows.push_back(k);
  }
  return rows;
}

bool angle_valid(const MotorLog& log, std::size_t k, const ScreeningConfig& s) {
  const double deg = log.angle_joint_rad[k] * kRadToDeg;
  return deg >= s.angle_valid_deg[0] && deg <= s.angle_valid_deg[1];
}

/// Spans [start, end] of consecutive offered rows for which `flag` holds (seconds from row 0).
template <class F>
std::vector<std::pair<double, double>> runs(const MotorLog& log,
                                            const std::vector<std::size_t>& rows, F flag) {
  std::vector<std::pair<double, double>> out;
  const double t0 = log.time_s[0];
  std::size_t a = 0;
  bool in = false;
  for (std::size_t r = 0; r <= rows.size(); ++r) {
    const bool f = r < rows.size() && flag(rows[r]);
    if (f && !in) {
      a = r;
      in = true;
    } else if (!f && in) {
      out.emplace_back(log.time_s[rows[a]] - t0, log.time_s[rows[r - 1]] - t0);
      in = false;
    }
  }
  return out;
}

/// Merges overlapping or touching spans (sorted by start).
std::vector<std::pair<double, double>> merged(std::vector<std::pair<double, double>> s) {
  std::sort(s.begin(), s.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& x : s) {
    if (!out.empty() && x.first <= out.back().second)
      out.back().second = std::max(out.back().second, x.second);
    else
      out.push_back(x);
  }
  return out;
}

}  // namespace

const char* to_string(FindingKind k) {
  switch (k) {
    case FindingKind::unconnected:
      return "unconnected channel";
    case FindingKind::failed_run:
      return "failed run";
    case FindingKind::low_excitation:
      return "too little excitation";
    case FindingKind::end_stop:
      return "end-stop contact";
    case FindingKind::stall:
      return "stall";
    case FindingKind::angle_out_of_range:
      return "angle out of range";
    case FindingKind::clock_gap:
      return "clock gap";
  }
  return "?";
}

namespace {

/// The velocity zero over the given rows (positions in the log).
VelocityZero velocity_zero_of(const MotorLog& log, const MotorFitConfig& config,
                              models::JointId joint, const std::vector<std::size_t>& rows) {
  VelocityZero z;
  z.rad_s = config.velocity_zero_offset_rad_s;
  z.method = "configured";
  if (!config.estimate_velocity_zero) return z;
  const double N = config.gear_ratio[static_cast<int>(joint)];
  // Stretches of valid angle without a clock gap; each adds its integral and its angle change.
  double integral = 0, angle_change = 0, span = 0;
  std::size_t a = 0;
  auto close = [&](std::size_t first, std::size_t last) {  // row positions in `rows`
    if (last <= first) return;
    const double T = log.time_s[rows[last]] - log.time_s[rows[first]];
    if (T < 1.0) return;  // too short to say anything beyond the angle's step
    for (std::size_t r = first; r < last; ++r)
      integral += 0.5 *
                  (log.velocity_motor_rad_s[rows[r]] + log.velocity_motor_rad_s[rows[r + 1]]) *
                  (log.time_s[rows[r + 1]] - log.time_s[rows[r]]);
    angle_change += log.angle_joint_rad[rows[last]] - log.angle_joint_rad[rows[first]];
    span += T;
  };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const bool ok = angle_valid(log, rows[r], config.screening);
    const bool gap =
        r > a && log.time_s[rows[r]] - log.time_s[rows[r - 1]] > config.screening.clock_gap_s;
    if (!ok || gap) {
      if (r > a) close(a, r - 1);
      a = ok ? r : r + 1;
    }
  }
  if (a < rows.size()) close(a, rows.size() - 1);
  z.span_s = span;
  if (span < config.velocity_zero_min_angle_span_s) {
    z.warning =
        fmt("only %.1f s of valid angle (need %.1f s) to estimate the velocity channel's zero: the "
            "configured %.5g rad/s is used",
            span, config.velocity_zero_min_angle_span_s, config.velocity_zero_offset_rad_s);
    return z;
  }
  z.rad_s = (integral - N * angle_change) / span;
  z.method = "angle";
  const double step = MeasurementModel{}.velocity_step_rad_s;
  const double counts = std::abs(z.rad_s - config.velocity_zero_offset_rad_s) / step;
  if (counts > config.velocity_zero_warn_counts)
    z.warning =
        fmt("the velocity channel reads %.3f rad/s at rest in this log, %.1f ADC counts from the "
            "configured %.5g rad/s: the log's own value is used",
            z.rad_s, counts, config.velocity_zero_offset_rad_s);
  return z;
}

}  // namespace

VelocityZero estimate_velocity_zero(const MotorLog& log, const MotorFitConfig& config,
                                    models::JointId joint, double start_s, double end_s) {
  return velocity_zero_of(log, config, joint, offered_rows(log, config, start_s, end_s));
}

namespace {

/// One log's screening under way: the rows offered, the findings so far; one kind of finding per
/// function.
struct ScreeningPass {
  const MotorLog& log;
  models::JointId joint;
  const ScreeningConfig& sc;
  const std::vector<std::size_t>& rows;
  LogScreening& out;
  double t0{}, first{}, last{};

  void add(FindingKind kind, double a, double b, std::string reason, bool excludes = true) {
    out.findings.push_back({kind, a, b, std::move(reason), excludes});
  }

  /// An unconnected driver input, and a failed run (the driver produced almost no current).
  void unconnected_or_failed() {
    if (looks_unconnected(log))
      add(FindingKind::unconnected, first, last,
          "the angle stays still while the velocity floats: an unconnected driver input (use the "
          "tested joint's channel)");
    // Failed run: the driver produced almost no current.
    std::size_t active = 0;
    for (std::size_t k : rows) active += std::abs(log.current_A[k]) > sc.failed_current_A;
    const double fraction = static_cast<double>(active) / static_cast<double>(rows.size());
    if (fraction < sc.failed_min_active_fraction)
      add(FindingKind::failed_run, first, last,
          fmt("current above %.3g A in only %.1f %% of the rows (need %.0f %%): the driver "
              "produced almost no current",
              sc.failed_current_A, 100.0 * fraction, 100.0 * sc.failed_min_active_fraction));
  }

  /// Too little excitation: the motor barely leaves stiction (not said of a failed run, whose
  /// finding says more). The peak current is set against the joint's Coulomb current in the
  /// reference values (docs/reference/model.md#reference-values).
  void low_excitation() {
    if (!out.findings.empty()) return;
    std::size_t moving = 0;
    double peak = 0;
    for (std::size_t k : rows) {
      moving +=
          std::abs(log.velocity_motor_rad_s[k] - out.velocity_zero.rad_s) > sc.moving_speed_rad_s;
      peak = std::max(peak, std::abs(log.current_A[k]));
    }
    const double fraction = static_cast<double>(moving) / static_cast<double>(rows.size());
    if (fraction >= sc.min_moving_fraction) return;
    const auto ref = models::reference::joint_motor(joint);
    add(FindingKind::low_excitation, first, last,
        fmt("the motor moves faster than %.0f rad/s in only %.1f %% of the rows (need %.0f %%), "
            "under currents up to %.2f A (the %s's Coulomb current is about %.2f A): the joint "
            "barely leaves stiction, and there is nothing to identify",
            sc.moving_speed_rad_s, 100.0 * fraction, 100.0 * sc.min_moving_fraction, peak,
            models::to_string(joint), ref.friction.coulomb_Nm / ref.torque_constant_Nm_per_A));
  }

  /// Angle sensor out of range: the velocity stays valid.
  void angle_out_of_range() {
    for (const auto& [a, b] :
         runs(log, rows, [&](std::size_t k) { return !angle_valid(log, k, sc); }))
      add(FindingKind::angle_out_of_range, a, b,
          fmt("angle reads outside %.0f..%.0f deg (the sensor's range): the angle is invalid "
              "here, the velocity is kept",
              sc.angle_valid_deg[0], sc.angle_valid_deg[1]),
          false);
  }

  /// End-stop contacts: within the margin of a mechanical stop, plus the settling after (contacts
  /// closer together than that are one: the angle's noise breaks a contact into runs).
  void end_stops() {
    for (double stop : sc.end_stops_deg[static_cast<int>(joint)]) {
      std::vector<std::pair<double, double>> contacts;
      for (const auto& [a, b] : runs(log, rows, [&](std::size_t k) {
             return angle_valid(log, k, sc) &&
                    std::abs(log.angle_joint_rad[k] * kRadToDeg - stop) <= sc.end_stop_margin_deg;
           }))
        contacts.emplace_back(a, b);
      // Contacts closer than twice the settling time are one.
      std::vector<std::pair<double, double>> joined;
      for (const auto& c : contacts) {
        if (!joined.empty() && c.first - joined.back().second <= 2 * sc.settle_s)
          joined.back().second = c.second;
        else
          joined.push_back(c);
      }
      for (const auto& [a, b] : joined)
        add(FindingKind::end_stop, a, b,
            fmt("angle within %.1f deg of the end stop at %.1f deg (excluded with %.1f s of "
                "approach and settling either side): the joint is not free",
                sc.end_stop_margin_deg, stop, sc.settle_s));
    }
  }

  /// Stalls: the motor at rest for a while under current (stiction). The angle is too noisy
  /// (+-1.5 deg on the elbow) and the motor can wind up the drive without the angle moving, so
  /// rest is judged on the velocity: its 11-point average (0.1 s) within a count of the zero,
  /// a run bridging up to 3 rows that leave it.
  std::vector<char> rest_mask() const {
    const double step = MeasurementModel{}.velocity_step_rad_s;
    std::vector<char> at_rest(rows.size(), 0);
    for (std::size_t q = 0; q < rows.size(); ++q) {
      const std::size_t a = q < 5 ? 0 : q - 5, b = std::min(rows.size() - 1, q + 5);
      double m = 0;
      for (std::size_t u = a; u <= b; ++u) m += log.velocity_motor_rad_s[rows[u]];
      m /= static_cast<double>(b - a + 1);
      at_rest[q] = std::abs(m - out.velocity_zero.rad_s) <= sc.stall_velocity_counts * step;
    }
    return at_rest;
  }

  /// The current channel's zero: at rest and (nearly) no current, nothing is commanded.
  void current_zero(const std::vector<char>& at_rest) {
    std::vector<double> quiet;
    for (std::size_t q = 0; q < rows.size(); ++q)
      if (at_rest[q] && std::abs(log.current_A[rows[q]]) < sc.failed_current_A)
        quiet.push_back(log.current_A[rows[q]]);
    out.current_zero.rows = quiet.size();
    if (quiet.size() >= 50) {
      std::nth_element(quiet.begin(), quiet.begin() + quiet.size() / 2, quiet.end());
      out.current_zero.A = quiet[quiet.size() / 2];
      const double count = MeasurementModel{}.current_step_A;
      if (std::abs(*out.current_zero.A) > count)
        out.current_zero.warning =
            fmt("the current channel reads %.4f A at rest with no current commanded (%zu rows), "
                "%.1f ADC counts from zero: check the driver's monitor offset",
                *out.current_zero.A, quiet.size(), std::abs(*out.current_zero.A) / count);
    }
  }

  /// Stalls: runs at rest of at least the minimum duration under a median current.
  void stalls(const std::vector<char>& at_rest) {
    std::size_t r = 0;
    while (r < rows.size()) {
      std::size_t e = r;
      while (e < rows.size()) {
        if (at_rest[e]) {
          ++e;
          continue;
        }
        std::size_t g = e;
        while (g < rows.size() && !at_rest[g] && g - e < 3) ++g;
        if (e > r && g < rows.size() && at_rest[g])
          e = g;
        else
          break;
      }
      const std::size_t end_pos = e == r ? r : e - 1;
      const double dur = log.time_s[rows[end_pos]] - log.time_s[rows[r]];
      if (dur >= sc.stall_min_duration_s) {
        std::vector<double> amps;
        for (std::size_t q = r; q <= end_pos; ++q) amps.push_back(std::abs(log.current_A[rows[q]]));
        std::nth_element(amps.begin(), amps.begin() + amps.size() / 2, amps.end());
        const double median = amps[amps.size() / 2];
        if (median >= sc.stall_min_current_A) {
          add(FindingKind::stall, log.time_s[rows[r]] - t0, log.time_s[rows[end_pos]] - t0,
              fmt("the motor stays at rest (velocity within %.0f count of zero) at %.1f deg for "
                  "%.1f s under a median %.2f A: the joint sticks (stiction or an obstruction), "
                  "which the smooth friction model cannot follow (excluded with %.1f s either "
                  "side)",
                  sc.stall_velocity_counts, log.angle_joint_rad[rows[r]] * kRadToDeg, dur, median,
                  sc.settle_s));
          r = end_pos + 1;
          continue;
        }
      }
      ++r;
    }
  }

  /// Gaps in the clock.
  void clock_gaps() {
    for (std::size_t q = 1; q < rows.size(); ++q) {
      const double h = log.time_s[rows[q]] - log.time_s[rows[q - 1]];
      if (h > sc.clock_gap_s)
        add(FindingKind::clock_gap, log.time_s[rows[q - 1]] - t0, log.time_s[rows[q]] - t0,
            fmt("%.0f ms between two rows (the logger's interval is 10 ms): the records are split "
                "here",
                1e3 * h));
    }
  }

  /// The spans left to fit between the exclusions.
  void usable_spans() {
    // Contacts and stalls disturb the motion around them too (the approach, the rebound, the 5 Hz
    // filter's memory): they are excluded with settle_s either side.
    std::vector<std::pair<double, double>> excluded;
    for (const auto& f : out.findings)
      if (f.excludes_velocity) {
        const bool widen = f.kind == FindingKind::end_stop || f.kind == FindingKind::stall;
        excluded.emplace_back(f.start_s - (widen ? sc.settle_s : 0.0),
                              f.end_s + (widen ? sc.settle_s : 0.0));
      }
    excluded = merged(excluded);
    double cursor = first;
    for (const auto& [a, b] : excluded) {
      const double lo = std::max(a, first), hi = std::min(b, last);
      if (hi < cursor) continue;
      if (lo > cursor) out.usable.emplace_back(cursor, lo);
      out.excluded_s += hi - std::max(lo, cursor);
      cursor = std::max(cursor, hi);
    }
    if (cursor < last) out.usable.emplace_back(cursor, last);
  }
};

}  // namespace

LogScreening screen_motor_log(const MotorLog& log, models::JointId joint,
                              const MotorFitConfig& config, double start_s, double end_s) {
  LogScreening out;
  out.path = log.path;
  const ScreeningConfig& sc = config.screening;
  const std::vector<std::size_t> rows = offered_rows(log, config, start_s, end_s);
  out.velocity_zero = velocity_zero_of(log, config, joint, rows);
  if (rows.size() < 2) return out;
  ScreeningPass p{log, joint, sc, rows, out};
  p.t0 = log.time_s[0];
  p.first = log.time_s[rows.front()] - p.t0;
  p.last = log.time_s[rows.back()] - p.t0;
  out.duration_s = p.last - p.first;
  if (sc.enabled) {
    p.unconnected_or_failed();
    p.low_excitation();
    p.angle_out_of_range();
    p.end_stops();
    const std::vector<char> at_rest = p.rest_mask();
    p.current_zero(at_rest);
    p.stalls(at_rest);
    p.clock_gaps();
    std::sort(out.findings.begin(), out.findings.end(),
              [](const auto& x, const auto& y) { return x.start_s < y.start_s; });
  }
  p.usable_spans();
  return out;
}

std::string screening_text(const LogScreening& s) {
  std::string out;
  const std::string name = s.path.substr(s.path.find_last_of('/') + 1);
  for (const auto& f : s.findings)
    out += "  " + name + ": " + to_string(f.kind) + fmt(" %.2f-%.2f s: ", f.start_s, f.end_s) +
           f.reason + (f.excludes_velocity ? " [excluded]\n" : "\n");
  if (!s.velocity_zero.warning.empty()) out += "  " + name + ": " + s.velocity_zero.warning + "\n";
  if (!s.current_zero.warning.empty()) out += "  " + name + ": " + s.current_zero.warning + "\n";
  return out;
}

nlohmann::json to_json(const LogScreening& s) {
  nlohmann::json findings = nlohmann::json::array();
  for (const auto& f : s.findings)
    findings.push_back({{"kind", to_string(f.kind)},
                        {"start_s", f.start_s},
                        {"end_s", f.end_s},
                        {"excluded", f.excludes_velocity},
                        {"reason", f.reason}});
  nlohmann::json usable = nlohmann::json::array();
  for (const auto& [a, b] : s.usable) usable.push_back({a, b});
  nlohmann::json vz = {{"rad_s", s.velocity_zero.rad_s},
                       {"method", s.velocity_zero.method},
                       {"valid_angle_s", s.velocity_zero.span_s}};
  if (!s.velocity_zero.warning.empty()) vz["warning"] = s.velocity_zero.warning;
  nlohmann::json cz = {{"A", s.current_zero.A ? nlohmann::json(*s.current_zero.A) : nullptr},
                       {"rows", s.current_zero.rows}};
  if (!s.current_zero.warning.empty()) cz["warning"] = s.current_zero.warning;
  return {{"path", s.path},       {"duration_s", s.duration_s}, {"excluded_s", s.excluded_s},
          {"findings", findings}, {"usable_s", usable},         {"velocity_zero", vz},
          {"current_zero", cz}};
}

}  // namespace axo::ident
