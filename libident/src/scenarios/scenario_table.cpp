#include "axo/ident/scenarios/scenario_table.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

namespace axo::ident {

ControllerScenario parse_controller_scenario(const std::string& s) {
  if (s == "trajectory") return ControllerScenario::trajectory;
  if (s == "admittance") return ControllerScenario::admittance;
  if (s == "load") return ControllerScenario::load;
  throw std::invalid_argument("scenario '" + s + "': expected trajectory, admittance or load");
}

const char* to_string(ControllerScenario s) {
  switch (s) {
    case ControllerScenario::trajectory:
      return "trajectory";
    case ControllerScenario::admittance:
      return "admittance";
    case ControllerScenario::load:
      return "load";
  }
  return "?";
}

runtime::ReferenceSample WearerIntent::at(double t_s) const {
  runtime::ReferenceSample r{initial_rad, 0.0, 0.0};
  for (const Move& m : moves) {
    if (t_s < m.start_s) break;
    if (t_s >= m.start_s + m.duration_s) {
      r = {m.to_rad, 0.0, 0.0};
      continue;
    }
    return runtime::BangBangJerkTrajectory(m.from_rad, m.to_rad, m.duration_s).at(t_s - m.start_s);
  }
  return r;
}

namespace {

/// The thesis's bang-bang-jerk test: 0 -> 1.57 rad in 2 s on both joints, then 2 s of hold.
ScenarioPlan trajectory_plan() {
  ScenarioPlan p;
  p.initial.theta_rad = {0.0, 0.0};
  std::vector<double> ts;
  std::vector<std::array<double, 2>> th;
  const runtime::BangBangJerkTrajectory bb(0.0, 1.57, 2.0);
  for (int k = 0; k <= 200; ++k) {
    ts.push_back(k * 0.01);
    th.push_back({bb.at(k * 0.01).theta_rad, bb.at(k * 0.01).theta_rad});
  }
  th.back() = {1.57, 1.57};
  p.trajectory = std::make_unique<arm::JointTrajectory>(std::move(ts), std::move(th));
  p.duration_s = 4.0;
  p.move_start_s = 0;
  p.hold_end_s = p.duration_s;
  p.target_rad = 1.57;
  p.travel_rad = 1.57;
  return p;
}

/// The wearer flexes the elbow 0.3 -> 1.3 rad, holds, extends back (2 s moves, 2 s hold).
ScenarioPlan admittance_plan() {
  ScenarioPlan p;
  p.initial.theta_rad = {0.0, 0.3};
  p.intent = {0.3, {{1.0, 2.0, 0.3, 1.3}, {5.0, 2.0, 1.3, 0.3}}};
  p.has_wearer = true;
  p.duration_s = 8.0;
  p.move_start_s = 1.0;
  p.hold_end_s = 5.0;
  p.target_rad = 1.3;
  p.travel_rad = 1.0;
  return p;
}

/// The wearer lifts a disc in the hand 0.3 -> 1.2 rad in 1.5 s and holds it to the end.
ScenarioPlan load_plan(double load_kg) {
  ScenarioPlan p;
  p.initial.theta_rad = {0.0, 0.3};
  p.intent = {0.3, {{0.5, 1.5, 0.3, 1.2}}};
  p.has_wearer = true;
  p.load_kg = load_kg;
  p.duration_s = 10.0;
  p.move_start_s = 0.5;
  p.hold_end_s = 10.0;
  p.target_rad = 1.2;
  p.travel_rad = 0.9;
  return p;
}

}  // namespace

ScenarioPlan scenario_plan(const ControllerScenarioOptions& options) {
  switch (options.scenario) {
    case ControllerScenario::trajectory:
      return trajectory_plan();
    case ControllerScenario::admittance:
      return admittance_plan();
    case ControllerScenario::load:
      return load_plan(options.load_kg);
  }
  throw std::invalid_argument("scenario_plan: unknown scenario");
}

}  // namespace axo::ident
