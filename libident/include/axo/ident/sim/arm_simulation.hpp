// Simulation of the assembled two-joint arm (`docs/reference/model.md#the-two-joint-arm`) driven by
// sampled currents, or in closed loop with a controller that is asked for new currents at every
// controller tick.
//
// The equations are libmodels' arm_dynamics.hpp; this file integrates them with CVODES or with the
// thesis's forward Euler (thesis 7.7) at the sample step.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "axo/ident/sim/cvodes_integrator.hpp"
#include "axo/ident/sim/input_hold.hpp"
#include "axo/models/arm_dynamics.hpp"

namespace axo::ident {

struct ArmState {
  std::array<double, 2> theta_rad{};
  std::array<double, 2> dtheta_rad_s{};
};

struct ArmSimulationOptions {
  IntegratorOptions integrator{};
  InputHold hold{InputHold::first_order};
};

struct ArmTrajectory {
  std::vector<double> time_s;
  std::vector<ArmState> state;                   ///< at each sample instant
  std::vector<std::array<double, 2>> current_A;  ///< the current applied from each instant on
};

/// Open loop: currents sampled at time_s (one pair per instant).
ArmTrajectory simulate_arm(const models::ArmModel<double>& arm, const std::vector<double>& time_s,
                           const std::vector<std::array<double, 2>>& current_A,
                           const ArmState& initial, const ArmSimulationOptions& options = {});

/// The closed-loop hook: called at each tick with the time and the state measured then; returns
/// the motor currents held (zero-order) until the next tick.
using ArmController = std::function<std::array<double, 2>(double t_s, const ArmState& state)>;

/// Closed loop at a fixed tick (e.g. the controller's 5 ms) for `ticks` ticks from t0.
ArmTrajectory simulate_arm_closed_loop(const models::ArmModel<double>& arm, double t0_s,
                                       double tick_s, std::size_t ticks, const ArmState& initial,
                                       const ArmController& controller,
                                       const IntegratorOptions& integrator = {});

}  // namespace axo::ident
