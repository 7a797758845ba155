// Friction and sigmoid against the golden vectors and closed forms.
#include "axo/models/friction.hpp"

#include <gtest/gtest.h>

#include "axo/models/reference_values.hpp"
#include "support/golden.hpp"

using namespace axo::models;

TEST(Sigmoid, EqualsTheLogisticFormAndIsOdd) {
  for (double w : {-300.0, -10.0, -0.1, 0.0, 0.2, 5.0, 250.0}) {
    const double logistic = 2.0 / (1.0 + std::exp(-0.1383 * w)) - 1.0;
    EXPECT_NEAR(sgm(w, 0.1383), logistic, 1e-15);
    EXPECT_DOUBLE_EQ(sgm(-w, 0.1383), -sgm(w, 0.1383));
  }
  EXPECT_DOUBLE_EQ(sgm(1e6, 0.1), 1.0);  // no overflow for huge arguments
}

TEST(Friction, MatchesGoldenVectors) {
  AXO_REQUIRE_SHARED("spec/vectors/friction_current.json");
  const auto v =
      axo::test::read_json(axo::test::shared_dir() / "spec/vectors/friction_current.json");
  const auto omega = v["omega"].get<std::vector<double>>();
  for (const char* joint : {"shoulder", "elbow"}) {
    const auto& j = v[joint];
    const FrictionCurrent<double> f{j["beta"], j["gamma"], j["sigma"]};
    const auto i_f = j["i_f"].get<std::vector<double>>();
    const auto s = j["sgm"].get<std::vector<double>>();
    ASSERT_EQ(i_f.size(), omega.size());
    for (std::size_t k = 0; k < omega.size(); ++k) {
      EXPECT_NEAR(friction_current_A(f, omega[k]), i_f[k], 1e-12) << joint << " w=" << omega[k];
      EXPECT_NEAR(sgm(omega[k], f.sigma_s_per_rad), s[k], 1e-12);
    }
  }
}

TEST(Friction, TorqueIsTheScaledCurrent) {
  // tau_f,m = k_f i_f with b = k_f beta, tau_c = k_f gamma
  // (docs/reference/model.md#one-joint-motor-gear-and-friction).
  const FrictionCurrent<double> f = reference::friction_current(JointId::shoulder);
  const double k_f = 0.0645;
  const MotorFriction<double> m = scale_friction(f, k_f);
  for (double w : {-80.0, -1.0, 0.0, 3.0, 120.0})
    EXPECT_NEAR(friction_torque_motor_side_Nm(m, w), k_f * friction_current_A(f, w), 1e-15);
  // Thesis Table 6.2 x k_f reproduces Table 6.3 for the shoulder
  // (docs/reference/model.md#one-joint-motor-gear-and-friction).
  const MotorFriction<double> t63 = reference::joint_motor(JointId::shoulder).friction;
  EXPECT_NEAR(m.viscous_Nm_s_per_rad, t63.viscous_Nm_s_per_rad, 0.01 * t63.viscous_Nm_s_per_rad);
  EXPECT_NEAR(m.coulomb_Nm, t63.coulomb_Nm, 0.01 * t63.coulomb_Nm);
}
