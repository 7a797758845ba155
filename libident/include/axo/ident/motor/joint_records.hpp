// A joint's motor logs prepared for its fits: read, screened (log_screening.hpp), cut to the
// spans worth fitting, the current column zeroed and mapped, as records of time, command, current
// and velocity.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

/// One log (or one usable span of it) ready for fitting: rows after the idle start, velocity
/// corrected for the log's own zero, the logged current with its rate (for the monitor's lag).
struct JointFitRecord {
  std::string name;
  std::string path;
  std::vector<double> time_s;
  std::vector<double> current_A;         ///< as logged (the driver's monitor output)
  std::vector<double> current_rate_A_s;  ///< its rate, current_reconstruction.hpp
  std::vector<double> velocity_rad_s;
  double velocity_zero_rad_s{};  ///< subtracted from the logged velocity

  /// The current that drove the motor for a monitor time constant tau [s].
  std::vector<double> motor_current(double tau_s) const;
};

/// A log path with an optional time window: "PATH" or "PATH@START:END" (seconds from the log's
/// first row; either end may be empty), to leave out an end-stop contact or a stall.
struct LogSelection {
  std::string path;
  double start_s{0.0};
  double end_s{INFINITY};
};
LogSelection parse_log_selection(const std::string& text);

/// Rows of `log` in [start_s, end_s] as one record, the velocity zero estimated from the log
/// (log_screening.hpp) unless the configuration turns that off. No screening. Refuses
/// (InputError) an unconnected channel or a log too short to fit.
JointFitRecord prepare_joint_record(const MotorLog& log, models::JointId joint,
                                    const MotorFitConfig& config, double start_s = 0.0,
                                    double end_s = INFINITY);

enum class LogRole { fit, validation };

/// A log argument ("PATH" or "PATH@START:END") screened and cut into its usable spans.
struct PreparedLog {
  LogScreening screening;
  std::vector<JointFitRecord> records;  ///< one per usable span of at least 50 rows
};

/// Reads, screens (unless config.screening.enabled is false) and cuts one log. Refuses
/// (InputError, naming the file and the findings) an unconnected channel, a log with nothing left
/// to fit, and a validation log of which more than `validation_max_flagged_fraction` is flagged.
PreparedLog prepare_joint_log(const std::string& argument, models::JointId joint,
                              const MotorFitConfig& config, LogRole role);

/// The records of several prepared logs, in order.
std::vector<JointFitRecord> records_of(const std::vector<PreparedLog>& logs);

}  // namespace axo::ident
