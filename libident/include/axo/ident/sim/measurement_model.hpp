// What the lab's logger does to the true signals (the data README, "Units and timing"): a jittered
// 10 ms microcontroller clock with an idle first row, 10-bit ADC quantisation of angle, velocity
// and current with the velocity channel's zero offset, and sensor noise. The simulator applies it;
// the defaults are the figures measured on the real logs.
#pragma once

#include <vector>

#include "axo/ident/base/random_stream.hpp"

namespace axo::ident {
/// The simulated drivers' current lag [s]: a first-order lag between the current command and the
/// current, everywhere the project simulates the arm. The thesis's logs show the logged current
/// 35-38 ms behind the command (the data's README); part of that is the driver's current monitor
/// (18-26 ms identified by the motor fits), so the real motors' own lag is probably shorter. The
/// simulations take the whole, the pessimistic case for a controller.
inline constexpr double kSimulatedDriverCurrentLag_s = 0.036;
}  // namespace axo::ident

namespace axo::ident {

struct MeasurementModel {
  double angle_step_deg{0.296};         ///< potentiometer ADC step
  double angle_noise_steps{0.3};        ///< std. dev. of angle noise before quantisation [steps]
  double velocity_step_rad_s{0.61418};  ///< 5.865 rpm
  double velocity_zero_code{509.0};     ///< zero speed reads ADC 509 of 0..1023 (mid-scale 511.5)
  double velocity_noise_steps{0.3};
  double current_step_A{0.005865};
  double current_noise_steps{0.5};
  double driver_current_lag_s{kSimulatedDriverCurrentLag_s};  ///< see the constant
  /// Where the lag is: false, in the motor's current (the motor is driven by the lagged current
  /// it logs); true, in the driver's current monitor only (the motor follows the command at once,
  /// the log shows it lagged), as the real bench logs suggest (docs/results/motor-fits.md).
  bool current_lag_in_monitor{false};
  double first_gap_min_s{0.012}, first_gap_max_s{0.298};  ///< idle row 0, then a gap
};

/// Rounds to the micro-unit: ADC steps have at most 6 decimals, so the logs carry "0.498525"
/// rather than "0.49852500000000005".
double micro(double v);

/// Quantised, noisy angle reading [deg] of a true joint angle [deg].
double measure_angle_deg(const MeasurementModel& m, double angle_deg, RandomStream& rng);
/// Quantised, noisy "averaged speed" reading [rad/s], clipped to the ADC's 0..1023 codes.
double measure_velocity_rad_s(const MeasurementModel& m, double filtered_velocity,
                              RandomStream& rng);
/// Quantised, noisy current reading [A].
double measure_current_A(const MeasurementModel& m, double current_A, RandomStream& rng);

/// Sample instants in ms: row 0 at start_ms, then the idle gap, then 10 ms +- jitter with the real
/// logs' distribution (9 ms 11 %, 10 ms 67 %, 11 ms 20 %, 8 ms 1 %, 12-14 ms 1 %).
std::vector<long> logger_clock_ms(const MeasurementModel& m, std::size_t rows, long start_ms,
                                  RandomStream& rng);

}  // namespace axo::ident
