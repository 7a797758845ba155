// The on-arm runtime in closed loop on the simulated arm (CVODES): the computed-torque controller
// tracks the thesis's test trajectory, has the designed poles, and carries a held load. The tests
// that need no simulator are in tests/runtime/ (they also run in the runtime-only build).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "axo/ident/sim/arm_plant.hpp"
#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/reference_generators.hpp"
#include "axo/runtime/safety_limits.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

nlohmann::json truth_arm_pack() {
  nlohmann::json p = {{"format", "axo-pack"},
                      {"version", 1},
                      {"kind", "arm"},
                      {"parameters", models::to_json(ident::reference_truth())}};
  return models::seal_pack(p);
}

}  // namespace

TEST(ComputedTorque, TracksTheThesisTrajectoryOnTheSimulatedArm) {
  const ConfigPtr cfg = load_arm_pack(truth_arm_pack(), "truth");
  ComputedTorqueController ctl(cfg);
  const BangBangJerkTrajectory elbow(0.3, 1.87, 2.0),
      shoulder(0.2, 0.9, 2.0);  // thesis: 1.57 rad in 2 s
  double worst = 0;
  const auto traj = ident::simulate_arm_closed_loop(
      cfg->arm.model(), 0.0, 0.005, 600, ident::ArmState{{0.2, 0.3}, {0.0, 0.0}},
      [&](double t, const ident::ArmState& s) -> std::array<double, 2> {
        ControllerInput in;
        in.theta_rad = s.theta_rad;
        in.dtheta_rad_s = s.dtheta_rad_s;
        const ReferenceSample r[2] = {shoulder.at(t), elbow.at(t)};
        for (int j = 0; j < 2; ++j) {
          in.theta_ref_rad[j] = r[j].theta_rad;
          in.dtheta_ref_rad_s[j] = r[j].dtheta_rad_s;
          in.ddtheta_ref_rad_s2[j] = r[j].ddtheta_rad_s2;
          worst = std::max(worst, std::abs(r[j].theta_rad - s.theta_rad[j]));
        }
        in.enable = true;
        const ControllerOutput o = ctl.tick(in);
        EXPECT_FALSE(o.saturated[0] || o.saturated[1]) << t;
        return o.current_A;
      });
  EXPECT_LT(worst, 0.01);  // a perfect model linearises exactly: only the 5 ms hold remains
  EXPECT_NEAR(traj.state.back().theta_rad[1], 1.87, 0.002);
}

TEST(ComputedTorque, ClosedLoopHasTheDesignedTriplePoleAtMinusSix) {
  // With a perfect model the linearised error obeys e''' + K_v e'' + K_p e' + K_i e = 0 for the
  // integral of e, poles (s + 6)^3 for the thesis gains. For a reference step D from rest:
  // e(t) = D e^(-6t) (1 + 6t - 36t^2). Tolerance: 2 % of the step, the effect of the 5 ms hold
  // of the current between ticks (a first-order delay of 2.5 ms against a 170 ms time constant).
  const ConfigPtr cfg = load_arm_pack(truth_arm_pack(), "truth");
  ComputedTorqueController ctl(cfg);
  const double D = 0.05, theta0 = 0.6;
  double worst = 0;
  ident::simulate_arm_closed_loop(
      cfg->arm.model(), 0.0, 0.005, 400, ident::ArmState{{0.5, theta0}, {0.0, 0.0}},
      [&](double t, const ident::ArmState& s) -> std::array<double, 2> {
        const double expected = D * std::exp(-6 * t) * (1 + 6 * t - 36 * t * t);
        worst = std::max(worst, std::abs((theta0 + D - s.theta_rad[1]) - expected));
        ControllerInput in;
        in.theta_rad = s.theta_rad;
        in.dtheta_rad_s = s.dtheta_rad_s;
        in.theta_ref_rad = {0.5, theta0 + D};
        in.enable = true;
        return ctl.tick(in).current_A;
      });
  EXPECT_LT(worst, 0.02 * D);
}

struct MismatchCase {
  double dynamics;  ///< inertias, friction, link masses of the controller's model
  double k_t;       ///< its torque constants (a uniform scale of everything would cancel)
  /// Whether thesis 3.2.1's "no overshoot" holds. It does not when the model under-estimates the
  /// torque the arm needs (lighter dynamics, or a larger k_t): the integrator charges during the
  /// move and overshoots when the trajectory stops (1.1-1.4 % of the travel;
  /// docs/reference/runtime.md).
  bool no_overshoot;
};

class Mismatch : public ::testing::TestWithParam<MismatchCase> {};

TEST_P(Mismatch, TrajectoryTestHasNoOvershootAndNoSteadyStateError) {
  // The plant is the truth; the controller's model is off by +-20 % in its dynamics or in its
  // torque constants (thesis 3.2.1: no overshoot, zero steady-state error). Trajectory: the
  // thesis's 0 -> 1.57 rad in 2 s on the elbow (from 0.2 rad, inside the range), shoulder held,
  // then a 3 s hold.
  const double f = GetParam().dynamics;
  auto p = ident::reference_truth();
  for (auto& j : p.joint) {
    j.motor.inertia_motor_side_kg_m2 *= f;
    j.motor.torque_constant_Nm_per_A *= GetParam().k_t;
    j.motor.friction.viscous_Nm_s_per_rad *= f;
    j.motor.friction.coulomb_Nm *= f;
  }
  for (auto& l : p.links.link) {
    l.mass_kg *= f;
    l.inertia_com_kg_m2 *= f;
  }
  const ConfigPtr cfg = load_arm_pack(models::seal_pack({{"format", "axo-pack"},
                                                         {"version", 1},
                                                         {"kind", "arm"},
                                                         {"parameters", models::to_json(p)}}),
                                      "mismatch");
  ComputedTorqueController ctl(cfg);
  const BangBangJerkTrajectory elbow(0.2, 1.77, 2.0);
  double peak = -1e9;
  const auto traj = ident::simulate_arm_closed_loop(
      ident::reference_truth().model(), 0.0, 0.005, 1000, ident::ArmState{{0.5, 0.2}, {0.0, 0.0}},
      [&](double t, const ident::ArmState& s) -> std::array<double, 2> {
        peak = std::max(peak, s.theta_rad[1]);
        const ReferenceSample r = elbow.at(t);
        ControllerInput in;
        in.theta_rad = s.theta_rad;
        in.dtheta_rad_s = s.dtheta_rad_s;
        in.theta_ref_rad = {0.5, r.theta_rad};
        in.dtheta_ref_rad_s = {0.0, r.dtheta_rad_s};
        in.ddtheta_ref_rad_s2 = {0.0, r.ddtheta_rad_s2};
        in.enable = true;
        return ctl.tick(in).current_A;
      });
  std::printf(
      "model dynamics x%.1f, k_t x%.1f: peak %.5f rad (target 1.77), final error %.2e rad\n", f,
      GetParam().k_t, peak, 1.77 - traj.state.back().theta_rad[1]);
  if (GetParam().no_overshoot) {
    EXPECT_LT(peak - 1.77, 0.005 * 1.57);  // below 0.5 % of the travel
  }
  EXPECT_NEAR(traj.state.back().theta_rad[1], 1.77, 1e-3);  // integral action: no steady error
  EXPECT_NEAR(traj.state.back().theta_rad[0], 0.5, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(PlusMinusTwentyPercent, Mismatch,
                         ::testing::Values(MismatchCase{1.0, 1.0, true},
                                           MismatchCase{0.8, 1.0, false},
                                           MismatchCase{1.2, 1.0, true},
                                           MismatchCase{1.0, 0.8, true},
                                           MismatchCase{1.0, 1.2, false}),
                         [](const auto& info) {
                           return "dynamics" +
                                  std::to_string(static_cast<int>(info.param.dynamics * 10)) +
                                  "_kt" + std::to_string(static_cast<int>(info.param.k_t * 10));
                         });

TEST(TorqueMode, CarriesMoreThanHalfOfAHeldLoad) {
  // Thesis 3.2 / 15.2: the arm must carry 50 % of a load the wearer holds. A 560 g disc in the
  // hand (thesis 15.2) is added to the simulated plant, not to the controller's model. The wearer
  // holds the elbow at 1.2 rad with a stiff PD (their torque tau_h, known to the controller here:
  // the estimator's accuracy is tested elsewhere). In torque mode with K_tau = 2, statics give
  // tau_h (1 + K_tau) = tau_load, so the arm carries K_tau / (1 + K_tau) = 2/3 of the load.
  const double load_kg = 0.56;
  auto plant = ident::reference_truth().model();
  plant.links = ident::with_hand_load(plant.links, load_kg);
  const auto& fore = plant.links.link[1];
  const ConfigPtr cfg = load_arm_pack(truth_arm_pack(), "truth");  // knows nothing of the load
  ComputedTorqueController ctl(cfg);
  const double target = 1.2, kt_e = cfg->arm.joint[1].motor.torque_constant_Nm_per_A;
  double tau_h = 0;
  const auto traj = ident::simulate_arm_closed_loop(
      plant, 0.0, 0.005, 2000, ident::ArmState{{0.4, target}, {0.0, 0.0}},
      [&](double, const ident::ArmState& s) -> std::array<double, 2> {
        tau_h = 20.0 * (target - s.theta_rad[1]) - 2.0 * s.dtheta_rad_s[1];  // the wearer
        ControllerInput in;
        in.mode = ControlMode::torque;
        in.human_torque_Nm = tau_h;
        in.theta_rad = s.theta_rad;
        in.dtheta_rad_s = s.dtheta_rad_s;
        in.theta_ref_rad = {0.4, 0.0};
        in.enable = true;
        std::array<double, 2> i = ctl.tick(in).current_A;
        i[1] += tau_h / (50.0 * kt_e);  // the wearer's torque acts at the joint like motor torque
        return i;
      });
  const auto& end = traj.state.back();
  const double tau_load =
      load_kg * 9.816 * fore.length_m * std::sin(end.theta_rad[0] + end.theta_rad[1]);
  const double share = 1.0 - tau_h / tau_load;
  std::printf(
      "load share carried by the arm: %.1f %% (requirement 50 %%, K_tau / (1 + K_tau) = 66.7 %%)\n",
      100 * share);
  EXPECT_NEAR(end.dtheta_rad_s[1], 0.0, 1e-3);  // settled
  EXPECT_GE(share, 0.5);
  // 2/3 up to the coupling of the shoulder loop: the shoulder's extra torque for the load comes
  // from its acceleration demand y_0 (n^ knows no load), which B^ also passes to the elbow as
  // B^_10 y_0 (68.9 %; 68.8 % with the shoulder's integrator off, so it is not windup).
  EXPECT_NEAR(share, 2.0 / 3.0, 0.05);
}
