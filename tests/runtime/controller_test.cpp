// The runtime controller without the simulator (runs in the runtime-only build and under
// qemu-arm for armhf): pack loading refuses bad packs naming the field; the reference generators;
// the safety layer clamps, stops and latches; tick() allocates nothing and swaps configurations
// only between ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/arm_runtime_config.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/reference_generators.hpp"
#include "axo/runtime/safety_limits.hpp"
#include "support/allocation_counter.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

/// The bundled dataset's ground truth (docs/reference/model.md#reference-values values), as a
/// sealed arm pack.
nlohmann::json truth_arm_pack() {
  std::ifstream in(AXO_TEST_SOURCE_DIR "/datasets/synthetic/truth.pack.json");
  return nlohmann::json::parse(in);
}

std::string error_of(const nlohmann::json& pack) {
  try {
    load_arm_pack(pack, "p.json");
  } catch (const PackError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(PackLoader, APackMarkedPoorIsRefusedUnlessAllowed) {
  nlohmann::json p = truth_arm_pack();
  p["quality"] = {{"poor", true},
                  {"reasons", {"validation NMSE 0.7 is below the requirement 0.80"}}};
  p = models::seal_pack(p);
  const std::string e = error_of(p);
  EXPECT_NE(e.find("p.json: field 'quality'"), std::string::npos) << e;
  EXPECT_NE(e.find("below the requirement"), std::string::npos) << e;
  EXPECT_NE(load_arm_pack(p, "p.json", PackTrust{std::nullopt, true}), nullptr);
  EXPECT_NE(load_arm_pack(p, "p.json", offline_study()), nullptr);
  p["quality"]["poor"] = false;
  EXPECT_EQ(error_of(models::seal_pack(p)), "(accepted)");
}

TEST(PackLoader, AcceptsAGoodArmPack) {
  const ConfigPtr c = load_arm_pack(truth_arm_pack(), "p.json");
  EXPECT_DOUBLE_EQ(c->arm.joint[1].motor.torque_constant_Nm_per_A, 0.0764);
}

TEST(PackLoader, RefusesBadPacksNamingTheField) {
  nlohmann::json p = truth_arm_pack();
  p["parameters"]["joints"]["elbow"]["k_t"] = 76.4;  // mN m/A slipped in: checksum now wrong
  EXPECT_EQ(error_of(p),
            "p.json: field 'checksum': does not match the pack's content (edited or damaged)");
  EXPECT_EQ(error_of(models::seal_pack(p)).substr(0, 84),
            "p.json: field 'parameters.joints.elbow.k_t': 76.400000 is outside the physical range");
  nlohmann::json q = truth_arm_pack();
  q["kind"] = "muscle";
  EXPECT_EQ(error_of(models::seal_pack(q)), "p.json: field 'kind': expected 'arm', found 'muscle'");
  nlohmann::json r = truth_arm_pack();
  r["version"] = 2;
  EXPECT_EQ(error_of(models::seal_pack(r)), "p.json: field 'version': only version 1 is known");
  nlohmann::json s = truth_arm_pack();
  s["parameters"]["joints"]["shoulder"].erase("sigma");
  EXPECT_EQ(error_of(models::seal_pack(s)),
            "p.json: field 'parameters.joints.shoulder.sigma': missing");
  nlohmann::json t = truth_arm_pack();
  t.erase("checksum");
  EXPECT_EQ(error_of(t), "p.json: field 'checksum': missing (an unsealed pack is refused)");
}

TEST(Trajectory, BangBangJerkIsRestToRestAndContinuous) {
  const BangBangJerkTrajectory tr(0.0, 1.57, 2.0);
  EXPECT_DOUBLE_EQ(tr.at(0).theta_rad, 0.0);
  EXPECT_NEAR(tr.at(2.0 - 1e-9).theta_rad, 1.57, 1e-6);
  EXPECT_NEAR(tr.at(2.0 - 1e-9).dtheta_rad_s, 0.0, 1e-6);
  EXPECT_NEAR(tr.at(1.0).theta_rad, 0.785, 1e-9);  // symmetric: half way at half time
  // Peak acceleration J T / 4 at T/4.
  EXPECT_NEAR(tr.at(0.5).ddtheta_rad_s2, 32 * 1.57 / 8 * 0.5, 1e-9);
  EXPECT_THROW(BangBangJerkTrajectory(0, 1, 0), std::invalid_argument);
}

TEST(AdmittanceFilter, StepResponseOfTenOverSPlusTen) {
  Admittance a(0.005);
  double v = 0;
  for (int k = 0; k < 20; ++k) v = a.step(1.0);      // 0.1 s of 1 N m
  EXPECT_NEAR(v, 1.0 - std::exp(-10 * 0.1), 1e-12);  // exact for a held input
  EXPECT_THROW(Admittance(0.0), std::invalid_argument);
}

TEST(Safety, ClampsEveryCommandToTheCompiledInLimits) {
  ComputedTorqueController ctl(load_arm_pack(truth_arm_pack(), "truth"));
  ControllerInput in;
  in.enable = true;
  in.theta_rad = {0.5, 0.5};
  in.theta_ref_rad = {3.0, 2.5};  // far away: the PID asks for a huge current
  const ControllerOutput o = ctl.tick(in);
  EXPECT_TRUE(o.saturated[0] && o.saturated[1]);
  EXPECT_NEAR(o.current_A[0], 2.0, 1e-12);   // shoulder driver limit (12.76 N m needs 3.6 A)
  EXPECT_NEAR(o.current_A[1], 0.95, 1e-12);  // elbow driver limit
  // At the end of its range a joint is never pushed further out.
  in.theta_rad = {0.5, 150.0 * kDeg};
  in.theta_ref_rad = {0.5, 2.8};  // elbow beyond 150 deg, shoulder where it is
  EXPECT_EQ(ctl.tick(in).current_A[1], 0.0);
}

TEST(Safety, EmergencyStopDisablesBothDriversOnTheSameTick) {
  ComputedTorqueController ctl(load_arm_pack(truth_arm_pack(), "truth"));
  ControllerInput in;
  in.enable = true;
  in.theta_rad = {0.5, 0.5};
  in.theta_ref_rad = {0.6, 0.6};
  EXPECT_TRUE(ctl.tick(in).driver_enabled[0]);
  in.emergency_stop = true;
  const ControllerOutput o = ctl.tick(in);
  EXPECT_FALSE(o.driver_enabled[0] || o.driver_enabled[1]);
  EXPECT_EQ(o.current_A[0], 0.0);
  EXPECT_EQ(o.current_A[1], 0.0);
  EXPECT_TRUE(o.emergency_stopped);
}

TEST(Safety, BadSensorLatchesAFaultUntilAnExplicitReset) {
  ComputedTorqueController ctl(load_arm_pack(truth_arm_pack(), "truth"));
  ControllerInput in;
  in.enable = true;
  in.theta_rad = {0.5, NAN};
  EXPECT_EQ(ctl.tick(in).fault, Fault::non_finite_sensor);
  in.theta_rad = {0.5, 0.5};
  ControllerOutput o = ctl.tick(in);  // good reading again, but no reset: still latched
  EXPECT_EQ(o.fault, Fault::non_finite_sensor);
  EXPECT_FALSE(o.driver_enabled[0] || o.driver_enabled[1]);
  in.reset_fault = true;
  o = ctl.tick(in);
  EXPECT_EQ(o.fault, Fault::none);
  EXPECT_TRUE(o.driver_enabled[1]);
  in.reset_fault = false;
  in.theta_rad = {0.5, 4.0};  // 229 deg: no elbow can be there
  EXPECT_EQ(ctl.tick(in).fault, Fault::sensor_out_of_range);
}

TEST(RealTime, TickAllocatesNothingAndConfigSwapsBetweenTicks) {
  const ConfigPtr a = load_arm_pack(truth_arm_pack(), "a");
  ComputedTorqueController ctl(a);
  nlohmann::json other = truth_arm_pack();
  other["parameters"]["joints"]["elbow"]["k_t"] = 0.1;
  const ConfigPtr b = load_arm_pack(models::seal_pack(other), "b");
  ControllerInput in;
  in.enable = true;
  in.theta_rad = {0.5, 0.5};
  in.theta_ref_rad = {0.52, 0.55};
  const long before = axo::test::allocations();
  for (int k = 0; k < 100000; ++k) {
    in.dtheta_rad_s = {0.001 * (k % 7), -0.002 * (k % 5)};
    ctl.tick(in);
  }
  EXPECT_EQ(axo::test::allocations() - before, 0);
  ctl.request_config(b);
  EXPECT_EQ(ctl.config().source, "a");  // not mid-computation: only at the next tick
  ctl.tick(in);
  EXPECT_EQ(ctl.config().source, "b");
}
