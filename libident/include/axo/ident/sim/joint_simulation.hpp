// Simulation of one joint on the bench
// (`docs/reference/model.md#one-joint-motor-gear-and-friction`) driven by a sampled current.
//
// The model equations come from libmodels (joint_motor.hpp, driver_velocity_filter.hpp); this file
// only integrates them: with CVODES (accurate) or with the thesis's forward Euler at the log's own
// step. Each record starts from its own initial velocity; the driver's 5 Hz filter starts at the
// same value.
#pragma once

#include <vector>

#include "axo/ident/sim/cvodes_integrator.hpp"
#include "axo/ident/sim/input_hold.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

struct JointSimulationOptions {
  IntegratorOptions integrator{};
  InputHold hold{InputHold::first_order};
};

struct JointTrajectory {
  std::vector<double> omega_motor_rad_s;     ///< motor-side velocity at each sample time
  std::vector<double> omega_filtered_rad_s;  ///< the same after the driver's 5 Hz filter
  std::vector<double> angle_joint_rad;       ///< joint angle, theta0 + theta_m / N
};

/// Simulates at the sample instants time_s[k] with current_A[k] (sizes equal, times increasing).
/// With CVODES the filter is integrated with the motor (continuous); with forward Euler it is
/// applied to the Euler velocity samples by the exact first-order-hold update.
JointTrajectory simulate_joint(const models::JointMotor<double>& joint,
                               const std::vector<double>& time_s,
                               const std::vector<double>& current_A, double omega0_rad_s,
                               double angle0_rad, const JointSimulationOptions& options = {});

}  // namespace axo::ident
