// The controller scenarios' motions as data: where each starts, what the reference or the
// wearer's intent does, how long it runs and which window its figures are taken over.
#pragma once

#include <memory>
#include <vector>

#include "axo/arm/trajectory_file.hpp"
#include "axo/ident/scenarios/controller_scenarios.hpp"
#include "axo/ident/sim/arm_plant.hpp"
#include "axo/runtime/reference_generators.hpp"

namespace axo::ident {

/// The wearer's intent: piecewise rest-to-rest moves (bang-bang jerk) between holds.
struct WearerIntent {
  struct Move {
    double start_s, duration_s, from_rad, to_rad;
  };
  double initial_rad{};
  std::vector<Move> moves;
  /// The intended elbow angle, speed and acceleration at `t_s`.
  runtime::ReferenceSample at(double t_s) const;
};

/// One scenario's motion and the window its figures are taken over.
struct ScenarioPlan {
  ArmState initial;                                  ///< the arm at rest at t = 0
  WearerIntent intent;                               ///< the wearer's (admittance, load)
  std::unique_ptr<arm::JointTrajectory> trajectory;  ///< the reference (trajectory scenario)
  bool has_wearer{false};  ///< admittance and load: a simulated wearer drives the arm
  double load_kg{0.0};     ///< the disc in the hand (load scenario)
  double duration_s{}, move_start_s{}, hold_end_s{};
  double target_rad{}, travel_rad{};  ///< the moving joint's target and travel
};

/// The plan of `options.scenario` (its load from `options.load_kg`).
ScenarioPlan scenario_plan(const ControllerScenarioOptions& options);

}  // namespace axo::ident
