// Two-link arm terms against the golden vectors, and structural properties checked independently.
#include "axo/models/arm_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <numbers>
#include <random>

#include "axo/models/reference_values.hpp"
#include "support/golden.hpp"

using namespace axo::models;
using axo::test::near_rel;

namespace {

ArmModel<double> model_from_vectors(const nlohmann::json& p) {
  ArmModel<double> a;
  a.links.link[0] = {p["a0"], p["m0"], p["c0"], p["I0"]};
  a.links.link[1] = {p["a1"], p["m1"], p["c1"], p["I1"]};
  a.links.gravity_m_s2 = p["g"];
  for (int j = 0; j < 2; ++j) {
    a.joints[j].gear_ratio = p["N"][j];
    a.joints[j].inertia_motor_side_kg_m2 = p["Jm"][j];
    a.joints[j].torque_constant_Nm_per_A = p["k_t"][j];
    a.joints[j].friction = {p["b_motor_side"][j], p["tau_c_motor_side"][j], p["sigma"][j]};
  }
  return a;
}

Vec2<double> v2(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>()}; }

}  // namespace

TEST(ArmDynamics, MatchesGoldenVectorsAtTenStates) {
  AXO_REQUIRE_SHARED("spec/vectors/arm_states.json");
  const auto v = axo::test::read_json(axo::test::shared_dir() / "spec/vectors/arm_states.json");
  ArmModel<double> arm = model_from_vectors(v["parameters"]);
  ASSERT_EQ(v["states"].size(), 10u);
  for (const auto& s : v["states"]) {
    const Vec2<double> th = v2(s["theta"]), dth = v2(s["dtheta"]), i = v2(s["current"]);
    const Mat2<double> M = link_mass_matrix(arm.links, th);
    const Mat2<double> B = arm_inertia_matrix(arm, th);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        EXPECT_TRUE(near_rel(M(r, c), s["M"][r][c], 1e-12));
        EXPECT_TRUE(near_rel(B(r, c), s["B"][r][c], 1e-12));
      }
    const Vec2<double> V = coriolis_centrifugal_Nm(arm.links, th, dth);
    const Vec2<double> G = gravity_torque_Nm(arm.links, th);
    const Vec2<double> F = friction_joint_side_Nm(arm, dth);
    const Vec2<double> n = arm_bias_Nm(arm, th, dth);
    const Vec2<double> a = arm_acceleration(arm, th, dth, i);
    arm.friction_speed = FrictionSpeed::joint_erratum;
    const Vec2<double> n_err = arm_bias_Nm(arm, th, dth);
    arm.friction_speed = FrictionSpeed::motor;
    for (int j = 0; j < 2; ++j) {
      EXPECT_TRUE(near_rel(V(j), s["V"][j], 1e-12));
      EXPECT_TRUE(near_rel(G(j), s["G"][j], 1e-12));
      EXPECT_TRUE(near_rel(F(j), s["friction_joint_side"][j], 1e-12));
      EXPECT_TRUE(near_rel(n(j), s["n"][j], 1e-12));
      EXPECT_TRUE(near_rel(n_err(j), s["n_friction_at_joint_speed"][j], 1e-12));
      EXPECT_TRUE(near_rel(a(j), s["ddtheta"][j], 1e-10));
    }
  }
}

TEST(ArmDynamics, InertiaIsSymmetricPositiveDefiniteEverywhere) {
  const ArmModel<double> arm = reference::arm_model();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  for (int k = 0; k < 1000; ++k) {
    const Vec2<double> th(ang(rng), ang(rng));
    const Mat2<double> M = link_mass_matrix(arm.links, th);
    EXPECT_EQ(M(0, 1), M(1, 0));
    const Eigen::SelfAdjointEigenSolver<Mat2<double>> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(ArmDynamics, GravityIsTheGradientOfThePotential) {
  const ArmLinks L = reference::arm_links();
  const double h = 1e-6;
  for (double a : {-1.0, 0.3, 2.0})
    for (double b : {0.0, 0.7, 2.5}) {
      const Vec2<double> th(a, b);
      const Vec2<double> G = gravity_torque_Nm(L, th);
      for (int j = 0; j < 2; ++j) {
        Vec2<double> p = th, m = th;
        p(j) += h;
        m(j) -= h;
        EXPECT_NEAR(G(j), (gravity_potential_J(L, p) - gravity_potential_J(L, m)) / (2 * h), 1e-7);
      }
    }
}

TEST(ArmDynamics, CoriolisComesFromTheInertiaMatrix) {
  // Independent path: V = dM/dt q' - 1/2 d(q'^T M q')/dq (Christoffel form), by finite differences.
  const ArmLinks L = reference::arm_links();
  const Vec2<double> th(0.4, 1.1), dth(1.3, -0.7);
  const double h = 1e-6;
  Mat2<double> dM = Mat2<double>::Zero();
  Vec2<double> dT;
  for (int j = 0; j < 2; ++j) {
    Vec2<double> p = th, m = th;
    p(j) += h;
    m(j) -= h;
    const Mat2<double> Mp = link_mass_matrix(L, p), Mm = link_mass_matrix(L, m);
    dM += (Mp - Mm) / (2 * h) * dth(j);
    dT(j) = 0.5 * (dth.dot(Mp * dth) - dth.dot(Mm * dth)) / (2 * h);
  }
  const Vec2<double> expected = dM * dth - dT;
  const Vec2<double> V = coriolis_centrifugal_Nm(L, th, dth);
  EXPECT_NEAR(V(0), expected(0), 1e-7);
  EXPECT_NEAR(V(1), expected(1), 1e-7);
}

TEST(ArmDynamics, InverseDynamicsInvertsForwardDynamics) {
  const ArmModel<double> arm = reference::arm_model();
  const Vec2<double> th(0.2, 0.9), dth(0.5, -1.2), i(0.8, -0.3);
  const Vec2<double> a = arm_acceleration(arm, th, dth, i);
  const Vec2<double> tau = arm_inverse_dynamics_Nm(arm, th, dth, a);
  const Vec2<double> expected = motor_torque_joint_side_Nm(arm, i);
  EXPECT_NEAR(tau(0), expected(0), 1e-12);
  EXPECT_NEAR(tau(1), expected(1), 1e-12);
}
