// The configuration of axo-fit-motor: configs/fit-motor.json (compiled in as the defaults), with a
// user's file merged over it as a JSON merge patch and the result checked against a schema.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "axo/ident/sim/input_hold.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/models/arm_dynamics.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

struct Bounded3 {
  double initial, lower, upper;
};

struct MotorFitConfig {
  double velocity_zero_offset_rad_s{};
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

  nlohmann::json source;  ///< the merged JSON, recorded in packs
};

/// The compiled-in defaults (configs/fit-motor.json).
const char* default_motor_fit_config_text();

/// Defaults merged with the user's file (empty path: defaults only).
MotorFitConfig load_motor_fit_config(const std::string& user_path = "");

}  // namespace axo::ident
