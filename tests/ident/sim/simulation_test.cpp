// Simulation against the golden vectors, plus properties with independent truth: energy
// conservation of the frictionless unforced arm, and forward Euler converging to CVODES.
#include <gtest/gtest.h>

#include <cmath>

#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/reference_values.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

models::JointMotor<double> joint_from_vectors(const nlohmann::json& j) {
  models::JointMotor<double> p;
  p.inertia_motor_side_kg_m2 = j["J"];
  p.torque_constant_Nm_per_A = j["k_t"];
  const models::FrictionCurrent<double> f{j["beta"], j["gamma"], j["sigma"]};
  p.friction = models::scale_friction(f, j["k_f"].get<double>());
  return p;
}

std::vector<double> ms_to_s(const std::vector<double>& ms) {
  std::vector<double> s(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) s[k] = ms[k] * 1e-3;
  return s;
}

}  // namespace

class JointVectors : public ::testing::TestWithParam<std::string> {};

TEST_P(JointVectors, CvodesEulerAndDriverFilterMatch) {
  const std::string joint = GetParam();
  AXO_REQUIRE_SHARED("spec/vectors/joint_sim_" + joint + ".csv");
  const auto dir = test::shared_dir() / "spec/vectors";
  const auto params = test::read_json(dir / "joint_sim_params.json")["joints"][joint];
  const auto cols = test::read_columns(dir / ("joint_sim_" + joint + ".csv"));
  const auto t = ms_to_s(cols.at("time_ms"));
  const auto& i = cols.at("current_A");
  const auto p = joint_from_vectors(params);
  const double w0 = params["omega0"];

  JointSimulationOptions accurate;
  accurate.hold = InputHold::zero_order;
  accurate.integrator.relative_tolerance = 1e-11;
  accurate.integrator.absolute_tolerance = 1e-11;
  const auto sim = simulate_joint(p, t, i, w0, 0.0, accurate);
  JointSimulationOptions euler = accurate;
  euler.integrator.kind = IntegratorKind::forward_euler;
  const auto eul = simulate_joint(p, t, i, w0, 0.0, euler);

  const double tau = models::driver_velocity_filter_time_constant_s();
  double y = cols.at("omega")[0];
  double worst_acc = 0, worst_filt = 0, worst_foh = 0, worst_euler = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0)
      y = models::driver_velocity_filter_step_foh(y, cols.at("omega")[k - 1], cols.at("omega")[k],
                                                  t[k] - t[k - 1], tau);
    worst_acc = std::max(worst_acc, std::abs(sim.omega_motor_rad_s[k] - cols.at("omega")[k]));
    worst_filt = std::max(worst_filt, std::abs(sim.omega_filtered_rad_s[k] -
                                               cols.at("omega_filtered_continuous")[k]));
    worst_foh = std::max(worst_foh, std::abs(y - cols.at("omega_filtered_discrete_foh")[k]));
    worst_euler =
        std::max(worst_euler, std::abs(eul.omega_motor_rad_s[k] - cols.at("omega_euler")[k]));
  }
  // Tolerances from the vectors' README: simulations 1e-6 (accurate) and 1e-9 (Euler); the CSV
  // carries 12 significant digits (velocities up to ~100 rad/s: 1e-10 absolute).
  EXPECT_LT(worst_acc, 1e-6);
  EXPECT_LT(worst_filt, 1e-6);
  EXPECT_LT(worst_foh, 1e-8);
  EXPECT_LT(worst_euler, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Golden, JointVectors, ::testing::Values("elbow", "shoulder"));

TEST(ArmSimulation, MatchesGoldenVectors) {
  AXO_REQUIRE_SHARED("spec/vectors/arm_sim.csv");
  const auto dir = test::shared_dir() / "spec/vectors";
  const auto cols = test::read_columns(dir / "arm_sim.csv");
  const auto& t = cols.at("t_s");
  std::vector<std::array<double, 2>> i(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) i[k] = {cols.at("i0_A")[k], cols.at("i1_A")[k]};
  const auto arm = models::reference::arm_model();  // the vectors use the section-9 values
  const ArmState x0{{cols.at("theta0")[0], cols.at("theta1")[0]}, {0.0, 0.0}};
  ArmSimulationOptions opt;
  opt.hold = InputHold::zero_order;
  opt.integrator.relative_tolerance = 1e-11;
  opt.integrator.absolute_tolerance = 1e-12;
  const auto acc = simulate_arm(arm, t, i, x0, opt);
  opt.integrator.kind = IntegratorKind::forward_euler;
  const auto eul = simulate_arm(arm, t, i, x0, opt);
  for (std::size_t k = 0; k < t.size(); ++k) {
    for (int j = 0; j < 2; ++j) {
      const std::string s = std::to_string(j);
      EXPECT_NEAR(acc.state[k].theta_rad[j], cols.at("theta" + s)[k], 1e-6) << k;
      EXPECT_NEAR(acc.state[k].dtheta_rad_s[j], cols.at("dtheta" + s)[k], 1e-6) << k;
      EXPECT_NEAR(eul.state[k].theta_rad[j], cols.at("euler_theta" + s)[k], 1e-9) << k;
      EXPECT_NEAR(eul.state[k].dtheta_rad_s[j], cols.at("euler_dtheta" + s)[k], 1e-9) << k;
    }
  }
}

TEST(ArmSimulation, FrictionlessUnforcedArmConservesEnergy) {
  auto arm = models::reference::arm_model();
  for (auto& j : arm.joints) j.friction = {0.0, 0.0, 0.1};
  const std::size_t n = 1001;
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = 0.01 * static_cast<double>(k);  // 10 s
  const std::vector<std::array<double, 2>> zero(n, {0.0, 0.0});
  const ArmState x0{{1.2, 0.8}, {0.5, -1.0}};
  ArmSimulationOptions opt;
  opt.integrator.relative_tolerance = 1e-11;
  opt.integrator.absolute_tolerance = 1e-12;
  const auto sim = simulate_arm(arm, t, zero, x0, opt);
  using models::Vec2;
  auto energy = [&](const ArmState& s) {
    return models::arm_energy_J(arm, Vec2<double>(s.theta_rad[0], s.theta_rad[1]),
                                Vec2<double>(s.dtheta_rad_s[0], s.dtheta_rad_s[1]));
  };
  const double e0 = energy(sim.state.front());
  // Relative to the energy's swing scale: the potential's zero is arbitrary, so use the largest
  // kinetic energy reached as the reference.
  double kin_max = 0, drift = 0;
  for (const auto& s : sim.state) {
    const Vec2<double> dq(s.dtheta_rad_s[0], s.dtheta_rad_s[1]);
    kin_max = std::max(
        kin_max,
        0.5 * dq.dot(models::arm_inertia_matrix(arm, Vec2<double>(s.theta_rad[0], s.theta_rad[1])) *
                     dq));
    drift = std::max(drift, std::abs(energy(s) - e0));
  }
  ASSERT_GT(kin_max, 0.1);  // the arm really swings
  EXPECT_LT(drift / kin_max, 1e-6);
}

TEST(ArmSimulation, ForwardEulerConvergesToCvodesAtFirstOrder) {
  const auto arm = models::reference::arm_model();
  const ArmState x0{{0.3, 0.5}, {0.0, 0.0}};
  auto final_error = [&](double h) {
    const std::size_t n = static_cast<std::size_t>(std::llround(1.0 / h)) + 1;
    std::vector<double> t(n);
    std::vector<std::array<double, 2>> i(n);
    for (std::size_t k = 0; k < n; ++k) {
      t[k] = h * static_cast<double>(k);
      i[k] = {1.5, 0.3};  // constant: both holds agree, only the integrator differs
    }
    ArmSimulationOptions opt;
    opt.integrator.relative_tolerance = 1e-11;
    opt.integrator.absolute_tolerance = 1e-12;
    const auto ref = simulate_arm(arm, t, i, x0, opt);
    opt.integrator.kind = IntegratorKind::forward_euler;
    const auto eul = simulate_arm(arm, t, i, x0, opt);
    return std::abs(ref.state.back().dtheta_rad_s[0] - eul.state.back().dtheta_rad_s[0]) +
           std::abs(ref.state.back().dtheta_rad_s[1] - eul.state.back().dtheta_rad_s[1]);
  };
  const double e1 = final_error(0.01), e2 = final_error(0.005), e3 = final_error(0.0025);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e3, e2);
  // First order: halving the step halves the error (ratio within 1.7..2.3).
  EXPECT_NEAR(e1 / e2, 2.0, 0.3);
  EXPECT_NEAR(e2 / e3, 2.0, 0.3);
}

TEST(ArmSimulation, ClosedLoopHookSeesEveryTickAndHoldsItsCurrent) {
  const auto arm = models::reference::arm_model();
  std::size_t calls = 0;
  const ArmState x0{{0.0, 0.5}, {0.0, 0.0}};
  // A PD position loop through the hook must pull the elbow to its target.
  const auto traj = simulate_arm_closed_loop(
      arm, 0.0, 0.005, 800, x0, [&](double, const ArmState& s) -> std::array<double, 2> {
        ++calls;
        return {std::clamp(20.0 * (0.4 - s.theta_rad[0]) - 2.0 * s.dtheta_rad_s[0], -2.0, 2.0),
                std::clamp(8.0 * (1.0 - s.theta_rad[1]) - 0.8 * s.dtheta_rad_s[1], -0.95, 0.95)};
      });
  EXPECT_EQ(calls, 801u);
  EXPECT_EQ(traj.state.size(), 801u);
  EXPECT_NEAR(traj.time_s.back(), 4.0, 1e-12);
  EXPECT_NEAR(traj.state.back().theta_rad[1], 1.0, 0.05);
}

TEST(JointSimulation, FirstOrderHoldOfALinearRampIsExact) {
  // Closed form: frictionless joint, i(t) = c t  =>  w(t) = w0 + k_t c t^2 / (2 J).
  models::JointMotor<double> p = models::reference::joint_motor(models::JointId::elbow);
  p.friction = {0.0, 0.0, 0.1};
  std::vector<double> t, i;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.01 * k + 0.003 * (k % 3));  // irregular stamps
    i.push_back(0.5 * t.back());
  }
  JointSimulationOptions opt;
  opt.integrator.relative_tolerance = 1e-12;
  opt.integrator.absolute_tolerance = 1e-12;
  const auto sim = simulate_joint(p, t, i, 0.2, 0.0, opt);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double w =
        0.2 + p.torque_constant_Nm_per_A * 0.5 * t[k] * t[k] / (2 * p.inertia_motor_side_kg_m2);
    EXPECT_NEAR(sim.omega_motor_rad_s[k], w, 1e-6 * std::max(1.0, w));
  }
}
