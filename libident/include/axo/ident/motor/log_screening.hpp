// Screening of a motor log before it is fitted or scored: what in it breaks the joint model's
// assumptions, where, and why. The bench model (`docs/reference/model.md`) is a free joint driven
// by its current; a real log also holds end-stop contacts, stalls (stiction at a constant angle
// under current), readings of an angle sensor past its range, failed runs (the driver produced
// almost no current), an unconnected channel and gaps in the clock. Each finding carries its time
// span (seconds from the log's first row, as `@START:END` windows) and a reason a person can read.
//
// A log with too little excitation (the motor barely leaves stiction: its speed exceeds the
// configured moving speed in too few rows) holds nothing to identify: it is flagged whole.
//
// Findings that break the velocity model (end stops, stalls, clock gaps, failed runs, too little
// excitation) exclude their span from fits and scores; an angle out of range does not (the fits use
// velocity and current; the velocity stays valid there) but keeps the span out of the velocity-zero
// estimate.
//
// The velocity channel's zero is estimated from each log rather than assumed: the integral of the
// logged motor-side velocity must equal N times the change of the joint angle, so over a stretch
// of valid angle T long
//
//   zero = (integral of v dt - N (theta_end - theta_start)) / T,
//
// which needs no rest samples (the fit logs have almost none), no friction model, and is exact to
// the angle's ADC step over the stretch (0.005 rad x 50 / 60 s ~ 0.004 rad/s on a 60 s log).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

enum class FindingKind {
  unconnected,
  failed_run,
  low_excitation,
  end_stop,
  stall,
  angle_out_of_range,
  clock_gap
};
const char* to_string(FindingKind k);

struct ScreeningFinding {
  FindingKind kind{};
  double start_s{}, end_s{};  ///< seconds from the log's first row
  std::string reason;
  bool excludes_velocity{true};  ///< false: the angle only is invalid there
};

/// The velocity channel's zero of one log [rad/s] and how it was found.
struct VelocityZero {
  double rad_s{};
  std::string method;   ///< "angle" (the integral above), "configured" (fallback), "given"
  double span_s{};      ///< length of valid angle it rests on
  std::string warning;  ///< set when it differs from the configuration by more than allowed
};

/// What the current channel reads when nothing is commanded: the median over the rows where the
/// motor is at rest and the current is below the failed-run threshold. Reported, not subtracted
/// (on every real log it reads 0 within a count); a warning when it is further than a count.
struct CurrentZero {
  std::optional<double> A;  ///< unset: fewer than 50 such rows
  std::size_t rows{};
  std::string warning;
};

struct LogScreening {
  std::string path;
  CurrentZero current_zero;
  double duration_s{};  ///< of the rows offered (after skip_first_rows and any window)
  std::vector<ScreeningFinding> findings;
  VelocityZero velocity_zero;
  /// Spans left for fitting and scoring, seconds from the log's first row.
  std::vector<std::pair<double, double>> usable;
  double excluded_s{};  ///< time excluded by findings
  double excluded_fraction() const { return duration_s > 0 ? excluded_s / duration_s : 0.0; }
};

/// Screens rows [skip_first_rows, end) of `log` that fall in [start_s, end_s] (seconds from the
/// first row). With `config.screening.enabled` false only the velocity zero is estimated and the
/// whole window is usable.
LogScreening screen_motor_log(const MotorLog& log, models::JointId joint,
                              const MotorFitConfig& config, double start_s = 0.0,
                              double end_s = INFINITY);

/// The velocity zero of `log` by the angle integral over the rows in [start_s, end_s] whose angle
/// is valid, or the configured value when less than `min_angle_span_s` of valid angle remains.
VelocityZero estimate_velocity_zero(const MotorLog& log, const MotorFitConfig& config,
                                    models::JointId joint, double start_s = 0.0,
                                    double end_s = INFINITY);

/// Findings as printed (one line each, with the span) and as recorded in packs.
std::string screening_text(const LogScreening& s);
nlohmann::json to_json(const LogScreening& s);

}  // namespace axo::ident
