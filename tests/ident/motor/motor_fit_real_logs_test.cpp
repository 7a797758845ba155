// axo-fit-motor on the thesis's own logs (../shared/data/exo-arm-logs), compared with thesis
// Tables 6.2, 6.3, 7.3 and the NMSE figures of sections 6.2-6.3 and 7.4. The comparison is printed;
// the test fails when a value departs from the thesis by more than the tolerance documented here
// and in the README ("Real logs against the thesis"), where each departure is explained.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "axo/ident/motor/arm_refit.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/motor_fit_run.hpp"
#include "axo/models/reference_values.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

const std::string kLogs = "data/exo-arm-logs/";

std::vector<JointFitRecord> real(const std::string& joint, const std::vector<std::string>& specs,
                                 const MotorFitConfig& c) {
  std::vector<JointFitRecord> out;
  for (const auto& s : specs) {
    const LogSelection sel = parse_log_selection((test::shared_dir() / kLogs / joint / s).string());
    out.push_back(prepare_joint_record(read_motor_log(sel.path), models::parse_joint_id(joint), c,
                                       sel.start_s, sel.end_s));
  }
  return out;
}

void row(const char* what, double thesis, double ours) {
  std::printf("  %-34s thesis %10.5g   ours %10.5g   ratio %6.3f\n", what, thesis, ours,
              ours / thesis);
}

// The fit and validation sets (data README "Which tests are which"; the end-stop contacts of
// elbow rs_60_0.3 at 33.9 s and sw_60_0.3 from 58.5 s and the stall of sw_60_0.2 are cut off).
const std::vector<std::string> kElbowFit = {
    "motor1_rs_60_0.1.log", "motor1_rs_60_0.2.log", "motor1_rs_60_0.3.log@0:33.5",
    "motor1_sw_60_0.2.log@0:58", "motor1_sw_60_0.3.log@0:58"};
const std::vector<std::string> kElbowVal = {"motor1_rs_60_0.15.log", "motor1_e_sin_no_0.7.log"};
const std::vector<std::string> kShoulderFit = {"motor1_rs_60_0.1.log", "motor1_rs_60_0.3.log",
                                               "motor1_rs_60_0.5.log", "motor1_sw_60_0.3.log",
                                               "motor1_sw_60_0.5.log"};
const std::vector<std::string> kShoulderVal = {"motor1_s_sin_no_1.3.log",
                                               "motor1_s_sin_no_1.5.log"};

struct Thesis {
  double beta, gamma, sigma, k_t, fit_nmse, validation_nmse;
};
// Tables 6.2, 6.3 and sections 6.2.4 / 6.3.
const Thesis kThesis[2] = {{0.0030, 1.0245, 0.1383, 0.0708, 0.971, 0.953},
                           {0.0007, 0.5394, 0.0889, 0.0764, 0.927, 0.968}};

JointFitResult fit_real(models::JointId j, const MotorFitConfig& c) {
  const bool elbow = j == models::JointId::elbow;
  return fit_joint_two_stage(
      j, real(elbow ? "elbow" : "shoulder", elbow ? kElbowFit : kShoulderFit, c),
      real(elbow ? "elbow" : "shoulder", elbow ? kElbowVal : kShoulderVal, c), c);
}

}  // namespace

class ThesisJoint : public ::testing::TestWithParam<models::JointId> {};

TEST_P(ThesisJoint, TablesSixTwoSixThreeAndNmse) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  const models::JointId j = GetParam();
  const MotorFitConfig c = load_motor_fit_config();
  const JointFitResult r = fit_real(j, c);
  const Thesis& t = kThesis[static_cast<int>(j)];
  const auto& f = r.params.friction_current;
  std::printf("%s, two-stage, against the thesis:\n", models::to_string(j));
  row("beta = b/k_t [A s/rad] (Table 6.2)", t.beta, f.beta_A_s_per_rad);
  row("gamma = tau_c/k_t [A] (Table 6.2)", t.gamma, f.gamma_A);
  row("sigma [s/rad] (Table 6.2)", t.sigma, f.sigma_s_per_rad);
  row("k_t [N m/A] (Table 6.3)", t.k_t, r.params.motor.torque_constant_Nm_per_A);
  row("fit NMSE (6.2.4)", t.fit_nmse, r.fit.pooled_nmse);
  row("validation NMSE (6.3)", t.validation_nmse, r.validation.pooled_nmse);
  // The thesis's own Table 6.3 parameters, re-simulated on the same logs with J = I_m.
  const Scores thesis_on_logs =
      score_joint(models::reference::joint_motor(j),
                  real(j == models::JointId::elbow ? "elbow" : "shoulder",
                       j == models::JointId::elbow ? kElbowFit : kShoulderFit, c),
                  c.simulation);
  row("fit NMSE of Table 6.3 on these logs", t.fit_nmse, thesis_on_logs.pooled_nmse);

  // Documented tolerances (README): the Coulomb current within 20 %; viscous current and sigma
  // within a factor 3 (our steady-state selection undoes the driver's 5 Hz filter, which moves
  // them); NMSE no worse than the thesis by more than 0.05.
  EXPECT_NEAR(f.gamma_A, t.gamma, 0.20 * t.gamma);
  EXPECT_GT(f.beta_A_s_per_rad, t.beta / 3);
  EXPECT_LT(f.beta_A_s_per_rad, t.beta * 3);
  EXPECT_GT(f.sigma_s_per_rad, t.sigma / 3);
  EXPECT_LT(f.sigma_s_per_rad, t.sigma * 3);
  EXPECT_GT(r.fit.pooled_nmse, t.fit_nmse - 0.05);
  EXPECT_GT(r.validation.pooled_nmse, t.validation_nmse - 0.05);
  // k_t departs from Table 6.3 by a factor 2-3: with J = I_m the thesis's k_t cannot produce the
  // logged accelerations, and its parameters fit these logs far worse than ours (README).
  EXPECT_GT(r.params.motor.torque_constant_Nm_per_A, 1.5 * t.k_t);
  EXPECT_LT(r.params.motor.torque_constant_Nm_per_A, 4.0 * t.k_t);
  EXPECT_LT(thesis_on_logs.pooled_nmse, r.fit.pooled_nmse);
}

INSTANTIATE_TEST_SUITE_P(Real, ThesisJoint,
                         ::testing::Values(models::JointId::shoulder, models::JointId::elbow),
                         [](const auto& info) {
                           return std::string(models::to_string(info.param));
                         });

// The arm from the bench, as a user runs it: both joints fitted by axo-fit-motor's library call
// with no windows (the screening finds the contacts), the pack's method chosen by validation, then
// the MAP refit on the two-joint logs (thesis Table 7.1: both_new square waves and both_sine
// sinusoids; validated on both_new_1 and both_sine2; motor2 is the shoulder).
TEST(ThesisArm, TableSevenThreeAndTheRefitNmse) {
  AXO_REQUIRE_SHARED(kLogs + "README.md");
  const MotorFitConfig c = load_motor_fit_config();
  test::TempDir dir;
  const std::string root = (test::shared_dir() / kLogs).string();
  auto logs = [&](const char* joint, const std::vector<std::string>& names) {
    std::vector<std::string> out;
    for (const auto& n : names) out.push_back(root + joint + "/" + n.substr(0, n.find('@')));
    return out;
  };
  std::string pack_path[2];
  for (models::JointId j : {models::JointId::shoulder, models::JointId::elbow}) {
    const bool elbow = j == models::JointId::elbow;
    const char* name = elbow ? "elbow" : "shoulder";
    JointFitRequest req;
    req.joint = j;
    req.fit_logs = logs(name, elbow ? kElbowFit : kShoulderFit);
    req.validate_logs = logs(name, elbow ? kElbowVal : kShoulderVal);
    req.config = c;
    req.provenance = {"test", "test", "2026-12-15T00:00:00Z", {}};
    pack_path[static_cast<int>(j)] =
        dir.write(std::string(name) + ".json", run_joint_fit(req).pack.dump());
  }
  const std::string both = root + "both/";
  auto pair = [&](const char* t) {
    return both + "motor2_" + t + ".log:" + both + "motor1_" + t + ".log";
  };
  ArmRefitRequest arm;
  arm.shoulder_pack = pack_path[0];
  arm.elbow_pack = pack_path[1];
  arm.fit_pairs = {pair("both_new"), pair("both_sine")};
  arm.validate_pairs = {pair("both_new_1"), pair("both_sine2")};
  arm.config = c;
  arm.provenance = {"test", "test", "2026-12-15T00:00:00Z", {}};
  const nlohmann::json pack = run_arm_refit(arm).pack;
  const double before = pack["fit"]["nmse_before_refit"], after = pack["fit"]["nmse"],
               validation = pack["validation"]["nmse"];
  std::printf("arm refit against the thesis (Table 7.3, section 7.4):\n");
  row("velocity NMSE before refit", 0.533, before);
  row("velocity NMSE after refit (fit)", 0.845, after);
  row("velocity NMSE after refit (validation)", 0.826, validation);
  row("shoulder tau_c motor side [N m]", 0.0964,
      pack["parameters"]["joints"]["shoulder"]["coulomb_motor_side"]);
  row("elbow tau_c motor side [N m]", 0.0072,
      pack["parameters"]["joints"]["elbow"]["coulomb_motor_side"]);
  // The refit reaches the thesis's figures with no parameter at a bound.
  EXPECT_GE(after, 0.845);
  EXPECT_GE(validation, 0.826);
  EXPECT_TRUE(pack["at_bound"].empty()) << pack["at_bound"].dump();
  EXPECT_EQ(pack["procedure"]["refit"], "map");
  // Why the bench packs alone transfer badly (README, "Bench to arm"): the links' masses of the
  // configuration (CAD notes) are too light for the arm the logs show; the refit weighs them
  // well above 1, far outside its posterior's spread.
  double mu = NAN, mu_se = NAN;
  for (const auto& p : pack["std_error"].items())
    if (p.key() == "links.mass_scale") mu_se = p.value().get<double>();
  mu = pack["parameters"]["links"][0]["m"].get<double>() / c.links.link[0].mass_kg;
  std::printf("  links' mass scale %.3f +- %.3f\n", mu, mu_se);
  ASSERT_FALSE(std::isnan(mu_se));
  EXPECT_GT(mu - 5 * mu_se, 1.0);

  // configs/lab-arm-links.json holds the links as the refit measures them on two-joint logs outside
  // the thesis's pairs (both, both_march_1): that calibration is rerun and printed, not asserted
  // (it is this code's own output). What is asserted is the held-out prediction: with those links
  // the bench packs alone predict the thesis's pairs at least as well as the thesis's did before
  // its refit (0.533).
  ArmRefitRequest cal = arm;
  cal.fit_pairs = {pair("both"), pair("both_march_1")};
  cal.validate_pairs = {};
  const nlohmann::json cal_pack = run_arm_refit(cal).pack;
  const double mu_cal =
      cal_pack["parameters"]["links"][0]["m"].get<double>() / c.links.link[0].mass_kg;
  const double mu_cal_se = cal_pack["std_error"]["links.mass_scale"].get<double>();
  const MotorFitConfig lab =
      load_motor_fit_config((test::source_dir() / "configs/lab-arm-links.json").string());
  const double mu_lab = lab.links.link[0].mass_kg / c.links.link[0].mass_kg;
  std::printf("  links' mass scale from both, both_march_1: %.4f +- %.4f (lab config %.4f)\n",
              mu_cal, mu_cal_se, mu_lab);
  ArmRefitRequest with_lab = arm;
  with_lab.config = lab;
  const nlohmann::json lab_pack = run_arm_refit(with_lab).pack;
  row("before refit, lab links (fit pairs)", 0.533, lab_pack["fit"]["nmse_before_refit"]);
  row("before refit, lab links (validation)", 0.533, lab_pack["validation"]["nmse_before_refit"]);
  EXPECT_GE(lab_pack["fit"]["nmse_before_refit"].get<double>(), 0.533);
  EXPECT_GE(lab_pack["validation"]["nmse_before_refit"].get<double>(), 0.533);
  EXPECT_GE(lab_pack["fit"]["nmse"].get<double>(), 0.845);
  EXPECT_GE(lab_pack["validation"]["nmse"].get<double>(), 0.826);
  EXPECT_TRUE(lab_pack["at_bound"].empty()) << lab_pack["at_bound"].dump();
}
