// axo-controller-sim's scenarios (libident/controller_scenarios.hpp): the shipped control loop
// against the simulated arm and wearer, checked against closed forms and the thesis's
// requirements.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "axo/ident/scenarios/controller_scenarios.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "support/process.hpp"

using namespace axo;

namespace {

const std::string kPack = AXO_TEST_SOURCE_DIR "/datasets/synthetic/truth.pack.json";

arm::LoadedPacks packs_with_wearer() {
  arm::LoadedPacks p = arm::load_packs({kPack, "", std::nullopt});
  p.muscle = std::make_shared<const runtime::MuscleRuntimeConfig>(ident::bundled_wearer_truth());
  return p;
}

ident::ControllerScenarioResult run(ident::ControllerScenario s, double mismatch,
                                    const test::TempDir& d) {
  ident::ControllerScenarioOptions o;
  o.scenario = s;
  o.mismatch = mismatch;
  o.log_dir = d.path().string();
  const arm::LoadedPacks p = packs_with_wearer();
  o.wearer = p.muscle;
  return ident::run_controller_scenario(p, o);
}

}  // namespace

TEST(ControllerSim, TrajectoryEndsOnTargetWithinPlusMinusTwentyPercentMismatch) {
  for (double m : {-0.2, 0.0, 0.2}) {
    test::TempDir d("ctl-traj");
    const auto r = run(ident::ControllerScenario::trajectory, m, d);
    for (int j = 0; j < 2; ++j) {
      std::printf("mismatch %+.1f joint %d: overshoot %.4f rad, settling %.2f s, sse %.4f rad\n", m,
                  j, r.joint[j].overshoot_rad, r.joint[j].settling_time_s,
                  r.joint[j].steady_state_error_rad);
      // Thesis 3.2.1: zero steady-state error (integral action): within 0.01 rad after 2 s of
      // hold, about two steps of the angle sensor.
      EXPECT_LT(r.joint[j].steady_state_error_rad, 0.01) << m;
      // Settled (into 2 % of the travel) before the last 0.5 s of the 4 s run, so the window the
      // steady-state error is taken over is a settled one.
      EXPECT_LT(r.joint[j].settling_time_s, 4.0 - 0.5) << m;
    }
    EXPECT_EQ(r.run.reason, arm::StopReason::finished);
    EXPECT_LE(r.run.stats.max_abs_current_A[0], 2.0);
    EXPECT_LE(r.run.stats.max_abs_current_A[1], 0.95);
  }
}

TEST(ControllerSim, LoadShareMatchesTheStaticClosedFormOfTheAdmittanceLoop) {
  // At a still hold in admittance mode (elbow integrator off,
  // docs/reference/model.md#the-on-arm-controller): v = (g/p) tau_h, y_1 = (K_p T_c + K_v) v, and
  // the shoulder's loop carries its own share of the disc through B^'s first row. With the pack
  // equal to the plant (only the disc unmodelled), solving B^ y = (tau_load_shoulder, tau_load -
  // tau_h) with theta_0 = 0 gives
  //   share = 1 - tau_h / tau_load = 1 - (1 - B10 / B00) / (1 + c (B11 - B10 B01 / B00)),
  // c = (K_p T_c + K_v) g / p.
  test::TempDir d("ctl-load");
  const auto r = run(ident::ControllerScenario::load, 0.0, d);
  ASSERT_TRUE(r.load_share.has_value());
  const arm::LoadedPacks p = packs_with_wearer();
  const runtime::PidGains g;
  double mean_elbow = 0;
  int n = 0;
  for (std::size_t k = 0; k < r.time_s.size(); ++k)
    if (r.time_s[k] >= r.time_s.back() - 4.0) {
      mean_elbow += r.theta_rad[1][k];
      ++n;
    }
  mean_elbow /= n;
  const auto B = models::arm_inertia_matrix(p.arm->model, models::Vec2<double>(0.0, mean_elbow));
  const double c = (g.k_p * 0.005 + g.k_v) * g.admittance_gain / g.admittance_pole_rad_s;
  const double closed =
      1.0 - (1.0 - B(1, 0) / B(0, 0)) / (1.0 + c * (B(1, 1) - B(1, 0) * B(0, 1) / B(0, 0)));
  std::printf("load share %.1f %% (closed form %.1f %% at elbow %.3f rad; requirement 50 %%)\n",
              100 * *r.load_share, 100 * closed, mean_elbow);
  EXPECT_NEAR(*r.load_share, closed, 0.03);
  EXPECT_GE(*r.load_share, 0.5);  // thesis 3.2.4
}

TEST(ControllerSim, TheEstimatorSeesTheWearersTorqueWhenItRunsTheirOwnParameters) {
  test::TempDir d("ctl-adm");
  const auto r = run(ident::ControllerScenario::admittance, 0.0, d);
  ASSERT_TRUE(r.estimator_nmse.has_value());
  std::printf("estimated vs true wearer torque: NMSE %.3f\n", *r.estimator_nmse);
  // The same chain and parameters; what differs is when the EMG packets reach the loop (each tick
  // drains what arrived) and which 100 Hz instants the two grids use.
  EXPECT_GT(*r.estimator_nmse, 0.9);
  EXPECT_EQ(r.run.reason, arm::StopReason::finished);
}

TEST(ControllerSim, CommandLineWritesTheReport) {
  test::TempDir d("ctl-cli");
  test::Child c({AXO_TEST_BINARY_DIR "/apps/axo-controller-sim", "--arm", kPack, "--scenario",
                 "load", "--mismatch", "0.2", "--out", d / "out"},
                d.path().string(), "sim");
  ASSERT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.out().find("load share carried by the arm"), std::string::npos) << c.out();
  const auto j = nlohmann::json::parse(test::slurp(d / "out/report.json"));
  EXPECT_EQ(j["scenario"], "load");
  EXPECT_DOUBLE_EQ(j["mismatch"].get<double>(), 0.2);
  for (const char* joint : {"shoulder", "elbow"})
    for (const char* f : {"overshoot_rad", "settling_time_s", "steady_state_error_rad"})
      EXPECT_TRUE(j["joints"][joint].contains(f)) << joint << "." << f;
  EXPECT_TRUE(j["load_share"].is_number());
  const std::string html = test::slurp(d / "out/report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(test::slurp(d / "out/arm.log").find("# axo-arm-log 2"), std::string::npos);
  test::Child bad({AXO_TEST_BINARY_DIR "/apps/axo-controller-sim", "--arm", kPack, "--scenario",
                   "juggling", "--out", d / "out2"},
                  d.path().string(), "bad");
  EXPECT_EQ(bad.wait(), 2);  // a usage error
}

TEST(ControllerSim, AFailedRequirementExitsThreeAndEveryOutputSaysWhich) {
  // Plant dynamics x4 against the pack: the arm ends far from the target (the integrator's bound
  // cannot make up the missing torque), so zero steady-state error fails; the console, the JSON
  // and the HTML all say FAIL and name it, and the exit code is 3.
  test::TempDir d("ctl-fail");
  test::Child c({AXO_TEST_BINARY_DIR "/apps/axo-controller-sim", "--arm", kPack, "--scenario",
                 "trajectory", "--mismatch", "3", "--out", d / "out"},
                d.path().string(), "sim");
  ASSERT_EQ(c.wait(), 3) << c.err();
  EXPECT_NE(c.out().find("verdict: FAIL (not met: "), std::string::npos) << c.out();
  EXPECT_NE(c.out().find("shoulder_zero_steady_state_error"), std::string::npos) << c.out();
  const auto j = nlohmann::json::parse(test::slurp(d / "out/report.json"));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_FALSE(j["checks"]["shoulder_zero_steady_state_error"].get<bool>());
  EXPECT_GT(j["joints"]["shoulder"]["steady_state_error_rad"].get<double>(), 0.5);
  const std::string html = test::slurp(d / "out/report.html");
  EXPECT_NE(html.find("Verdict: <b class=fail>FAIL</b>: not met: "), std::string::npos);
  // The same at mismatch 0 passes every check: exit 0, PASS everywhere.
  test::Child ok({AXO_TEST_BINARY_DIR "/apps/axo-controller-sim", "--arm", kPack, "--scenario",
                  "trajectory", "--out", d / "ok"},
                 d.path().string(), "ok");
  ASSERT_EQ(ok.wait(), 0) << ok.out() << ok.err();
  EXPECT_NE(ok.out().find("verdict: PASS (every check met)"), std::string::npos) << ok.out();
  const auto k = nlohmann::json::parse(test::slurp(d / "ok/report.json"));
  EXPECT_EQ(k["verdict"], "pass");
  EXPECT_TRUE(k["failed_checks"].empty());
}

TEST(ControllerSim, NoOvershootAtTheMatchedModelWithTheCurrentLead) {
  // Thesis 3.2.1 on the trajectory test, with the drivers' 36 ms lag compensated by the lead on
  // the reference's feed-forward: at most 1 mrad at mismatch 0, and within 0.5 % of the travel
  // with the plant 20 % lighter. Without the lead the same run overshoots by several mrad.
  for (double m : {0.0, -0.2}) {
    test::TempDir d("ctl-overshoot");
    const auto r = run(ident::ControllerScenario::trajectory, m, d);
    for (int j = 0; j < 2; ++j) {
      std::printf("mismatch %+.1f joint %d: overshoot %.5f rad\n", m, j, r.joint[j].overshoot_rad);
      EXPECT_LE(r.joint[j].overshoot_rad, m == 0.0 ? 0.001 : ident::kNoOvershootTolerance_rad)
          << m << " " << j;
    }
  }
  test::TempDir d("ctl-overshoot-nolead");
  ident::ControllerScenarioOptions o;
  o.scenario = ident::ControllerScenario::trajectory;
  o.current_lead_s = 0.0;
  o.log_dir = d.path().string();
  const auto r = ident::run_controller_scenario(packs_with_wearer(), o);
  EXPECT_GT(std::max(r.joint[0].overshoot_rad, r.joint[1].overshoot_rad), 0.003);
}
