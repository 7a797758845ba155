// One-line human summaries of lab logs (duration, rate, ranges), and the statistics the simulator's
// output is compared with: sampling intervals and ADC quantisation steps.
#pragma once

#include <string>
#include <vector>

#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/motor_log.hpp"

namespace axo::ident {

struct SeriesStats {
  double min{}, max{};
  /// Smallest non-zero difference between any two values: the ADC step for quantised signals.
  double quantum{};
};

struct MotorLogStats {
  std::size_t rows{};
  double duration_s{};
  double median_interval_s{}, min_interval_s{}, max_interval_s{};  ///< from the second row on
  SeriesStats angle_joint_rad, velocity_motor_rad_s, current_A;
};

SeriesStats series_stats(const std::vector<double>& x);
MotorLogStats motor_log_stats(const MotorLog& log);

/// "motor1_rs_60_0.1.log: 6000 rows, 60.2 s, 99.9 Hz (dt 7..21 ms, median 10), angle 12.3..140.2
/// deg
///  (detected degrees), velocity -50.1..60.3 rad/s, current -0.70..0.70 A"
std::string summarize(const MotorLog& log);
std::string summarize(const InputLog& log);

}  // namespace axo::ident
