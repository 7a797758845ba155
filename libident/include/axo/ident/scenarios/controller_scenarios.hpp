// axo-controller-sim's scenarios: the shipped control loop
// (arm_program.hpp, the very code axo-arm runs) closed against the simulated arm (sim_arm_link.hpp)
// whose true dynamics may differ from the pack's, and, for the upper layers, a simulated wearer
// (simulated_wearer.hpp) whose EMG the on-arm estimator reads.
//
// - trajectory: the thesis's bang-bang-jerk test, 0 -> 1.57 rad in 2 s on both joints at once,
//   then 2 s of hold (thesis 3.2.1: no overshoot, no steady-state error).
// - admittance: the wearer flexes the elbow from 0.3 to 1.3 rad, holds, extends back (2 s moves,
//   2 s hold), the arm in admittance mode following their EMG torque; the shoulder holds.
// - load: the wearer lifts a 560 g disc in the hand from 0.3 to 1.2 rad and holds it, admittance
//   mode (thesis ch. 15). The share of the load's torque the arm carries at the hold, 1 -
//   tau_wearer / tau_load averaged over the hold's last 4 s, against the 50 % of thesis 3.2.4.
//
// Figures per joint, on the true (not the measured) angle: overshoot beyond the target, the
// settling time into 2 % of the travel, the steady-state error over the hold's last 0.5 s.
//
// The scenarios' motions are a table (scenario_table.hpp), the closed loop and its figures the
// harness (src/scenarios/scenario_harness.cpp), the checks src/scenarios/scenario_checks.cpp, the
// report scenario_report.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "axo/arm/arm_program.hpp"
#include "axo/ident/sim/measurement_model.hpp"

namespace axo::ident {

enum class ControllerScenario { trajectory, admittance, load };
ControllerScenario parse_controller_scenario(const std::string& s);
const char* to_string(ControllerScenario s);

struct ControllerScenarioOptions {
  ControllerScenario scenario{ControllerScenario::trajectory};
  double mismatch{0.0};  ///< plant dynamics x (1 + mismatch) against the pack
  std::uint64_t seed{1};
  double load_kg{0.56};
  double current_lag_s{kSimulatedDriverCurrentLag_s};
  /// The lead the controller gives its current against that lag (PidGains::current_lead_s): the
  /// plant's own lag by default, as a lab that has measured its drives would set it.
  double current_lead_s{kSimulatedDriverCurrentLag_s};
  bool undo_velocity_filter{true};  ///< as axo-arm does by default (arm_program.hpp)
  runtime::MuscleConfigPtr wearer;  ///< the wearer's true muscles (admittance, load)
  std::string log_dir;              ///< arm.log of the run
};

struct JointFigures {
  double target_rad{}, overshoot_rad{}, settling_time_s{}, steady_state_error_rad{};
};

struct ControllerScenarioResult {
  ControllerScenario scenario{};
  double mismatch{};
  std::vector<double> time_s;
  std::array<std::vector<double>, 2> theta_rad, reference_rad, current_A;
  std::vector<double> wearer_torque_Nm, estimated_torque_Nm, load_torque_Nm;
  std::array<JointFigures, 2> joint{};
  std::optional<double> load_share;
  std::optional<double> estimator_nmse;  ///< estimated vs true wearer torque
  arm::ArmRunResult run;
  std::vector<std::string> notes;
};

/// Runs one scenario. `packs.muscle` is the controller's estimator pack (admittance, load).
ControllerScenarioResult run_controller_scenario(const arm::LoadedPacks& packs,
                                                 const ControllerScenarioOptions& options);

/// Overshoot below which a response counts as "no overshoot": 0.5 % of the 1.57 rad travel.
inline constexpr double kNoOvershootTolerance_rad = 0.005 * 1.57;
/// Steady-state error below which it counts as zero: 0.01 rad, about two steps of the angle
/// sensor (0.296 deg a count).
inline constexpr double kZeroSteadyStateErrorTolerance_rad = 0.01;
/// The share of the load the arm must carry (thesis 3.2.4).
inline constexpr double kRequiredLoadShare = 0.5;

/// The scenario's checks against the thesis's requirements, each named ("elbow_no_overshoot",
/// "shoulder_zero_steady_state_error", "load_share_at_least_50_percent", "run_finished"): true
/// where met. The trajectory scenario checks no overshoot and zero steady-state error on both
/// joints; the load scenario the load share; every scenario that the run finished (no fault).
/// (In the wearer's scenarios an overshoot or an error is the wearer's, not the controller's.)
std::vector<std::pair<std::string, bool>> controller_checks(const ControllerScenarioResult& r);
/// True when every check passes; axo-controller-sim exits 3 otherwise.
bool controller_checks_pass(const ControllerScenarioResult& r);

}  // namespace axo::ident
