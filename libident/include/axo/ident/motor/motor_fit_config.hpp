// The configuration of axo-fit-motor: configs/fit-motor.json (compiled in as the defaults), with a
// user's file merged over it as a JSON merge patch and the result checked against a schema.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/sim/input_hold.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/models/arm_dynamics.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

struct Bounded3 {
  double initial, lower, upper;
};

/// What the log screening looks for (log_screening.hpp); thresholds from the real logs.
struct ScreeningConfig {
  bool enabled{true};
  std::array<std::vector<double>, 2> end_stops_deg{};  ///< shoulder, elbow: the mechanical stops
  double end_stop_margin_deg{2.0};
  std::array<double, 2> angle_valid_deg{-90.0, 185.0};  ///< the angle sensor's valid readings
  /// A stall: the velocity (5-point average, zero removed) within this many ADC counts of rest
  /// for at least the duration, under a median current of at least min_current_A.
  double stall_min_duration_s{1.0}, stall_velocity_counts{1.0}, stall_min_current_A{0.2};
  double failed_current_A{0.05}, failed_min_active_fraction{0.1};
  /// Too little excitation: the motor-side speed (zero removed) exceeds moving_speed_rad_s in
  /// fewer than min_moving_fraction of the rows; the joint barely leaves stiction.
  double moving_speed_rad_s{20.0}, min_moving_fraction{0.05};
  double clock_gap_s{0.05};
  double settle_s{0.3};  ///< flagged spans are widened by this after their end
  double validation_max_flagged_fraction{0.5};
};

struct MotorFitConfig {
  double
      velocity_zero_offset_rad_s{};  ///< the fallback and the value estimates are checked against
  bool estimate_velocity_zero{true};
  double velocity_zero_min_angle_span_s{5.0};
  double velocity_zero_warn_counts{1.0};
  bool fit_current_monitor{true};
  Bounded3 monitor_time_constant{0.0, 0.0, 0.1};  ///< [s]; fixed at `initial` unless fitted
  ScreeningConfig screening;
  std::array<double, 2> inertia_motor_side{};  ///< shoulder, elbow
  std::array<double, 2> gear_ratio{};
  std::size_t skip_first_rows{1};
  // Step 1
  int smoothing_points{5};
  double zero_acceleration_threshold_rad_s2{};
  int steady_window_points{1};
  bool steady_undo_driver_filter{false};
  Bounded3 beta{}, gamma{}, sigma{};
  // Step 2
  JointVelocitySimulation simulation{};
  Bounded3 k_t{}, k_f{};
  // One stage
  Bounded3 os_k_t{}, os_viscous{}, os_coulomb{}, os_sigma{};
  // Arm
  models::ArmLinks links{};
  std::array<double, 2> arm_coulomb_lower{}, arm_coulomb_upper{}, arm_sigma_lower{},
      arm_sigma_upper{};
  bool arm_refit_map{true};  ///< false: the thesis's refit of tau_c and sigma only
  double arm_link_mass_scale_lower{0.2}, arm_link_mass_scale_upper{5.0};
  double arm_link_mass_scale_prior_log_sd{0.5};  ///< log-normal prior on mu (links x mu)

  nlohmann::json source;  ///< the merged JSON, recorded in packs
};

/// The compiled-in defaults (configs/fit-motor.json).
const char* default_motor_fit_config_text();

/// Defaults merged with the user's file (empty path: defaults only).
MotorFitConfig load_motor_fit_config(const std::string& user_path = "");

}  // namespace axo::ident
