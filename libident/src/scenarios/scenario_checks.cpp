#include <string>
#include <utility>
#include <vector>

#include "axo/ident/scenarios/controller_scenarios.hpp"

namespace axo::ident {

std::vector<std::pair<std::string, bool>> controller_checks(const ControllerScenarioResult& r) {
  std::vector<std::pair<std::string, bool>> c;
  const char* names[2] = {"shoulder", "elbow"};
  if (r.scenario == ControllerScenario::trajectory)
    for (int k = 0; k < 2; ++k) {
      const JointFigures& f = r.joint[k];
      // A figure that could not be computed (NaN) fails: nothing is passed unmeasured.
      c.emplace_back(std::string(names[k]) + "_no_overshoot",
                     f.overshoot_rad <= kNoOvershootTolerance_rad);
      c.emplace_back(std::string(names[k]) + "_zero_steady_state_error",
                     f.steady_state_error_rad <= kZeroSteadyStateErrorTolerance_rad);
    }
  if (r.scenario == ControllerScenario::load)
    c.emplace_back("load_share_at_least_50_percent",
                   r.load_share && *r.load_share >= kRequiredLoadShare);
  c.emplace_back("run_finished", r.run.reason == arm::StopReason::finished);
  return c;
}

bool controller_checks_pass(const ControllerScenarioResult& r) {
  for (const auto& [name, ok] : controller_checks(r))
    if (!ok) return false;
  return true;
}

}  // namespace axo::ident
