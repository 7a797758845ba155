// axo-fit-motor's fits against independent truth: recovery of the known parameters behind the
// bundled synthetic logs (datasets/synthetic/truth.pack.json), an unbiased recovery when the data
// follow the model exactly, and the templated fitting integrator against CVODES.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/current_reconstruction.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/motor_fit_run.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/ident/synth/synthetic_lab.hpp"
#include "axo/models/pack/motor_parameters.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;
namespace fs = std::filesystem;

namespace {

const fs::path kData = test::source_dir() / "datasets/synthetic";

std::vector<JointFitRecord> logs(const std::string& joint, const std::vector<std::string>& tests,
                                 const MotorFitConfig& c) {
  std::vector<JointFitRecord> out;
  for (const auto& t : tests)
    out.push_back(
        prepare_joint_record(read_motor_log((kData / joint / ("motor1_" + t + ".log")).string(),
                                            AngleUnitChoice::detect),
                             models::parse_joint_id(joint), c));
  return out;
}

struct Case {
  models::JointId joint;
  std::vector<std::string> fit, validate;
};

}  // namespace

class Recovery : public ::testing::TestWithParam<Case> {};

// The identifiable quantities k_t/J, b/J, tau_c/J and sigma
// (docs/reference/model.md#one-joint-motor-gear-and-friction, point 3) come back within 4 standard
// errors (the larger of the covariance and the between-log figure), with a floor of 1 % for the
// bias the first-order hold of the driver's lagged current leaves (the next test shows it vanishes
// without the lag), and never beyond the 5 % the issue allows.
TEST_P(Recovery, IdentifiableQuantitiesFromTheBundledLogs) {
  const Case& c = GetParam();
  const MotorFitConfig config = load_motor_fit_config();
  const std::string name = models::to_string(c.joint);
  const auto truth_pack = read_pack_file((kData / "truth.pack.json").string());
  const auto truth = models::arm_parameters_from_json(truth_pack["parameters"])
                         .joint[static_cast<int>(c.joint)]
                         .motor;
  const auto fit = logs(name, c.fit, config), val = logs(name, c.validate, config);
  const auto two = fit_joint_two_stage(c.joint, fit, val, config);
  const auto one = fit_joint_one_stage(c.joint, fit, val, config, &two.params.motor);

  const double J = truth.inertia_motor_side_kg_m2;
  ASSERT_EQ(one.params.motor.inertia_motor_side_kg_m2, J);  // J is given, not fitted
  const double expected[4] = {truth.torque_constant_Nm_per_A / J,
                              truth.friction.viscous_Nm_s_per_rad / J,
                              truth.friction.coulomb_Nm / J, truth.friction.sigma_s_per_rad};
  const double scale[4] = {1 / J, 1 / J, 1 / J, 1};
  const char* label[4] = {"k_t/J", "b/J", "tau_c/J", "sigma"};
  for (int p = 0; p < 4; ++p) {
    const ParameterEstimate& e = one.stats.parameters[p];
    ASSERT_TRUE(e.std_error && e.between_logs_std_error) << label[p];
    const double se = std::max(*e.std_error, *e.between_logs_std_error) * scale[p];
    const double got = e.value * scale[p];
    const double tol = std::min(0.05 * expected[p], std::max(4 * se, 0.01 * expected[p]));
    std::cout << name << " " << label[p] << ": " << got << " vs truth " << expected[p] << " ("
              << 100 * (got / expected[p] - 1) << " %, tolerance " << 100 * tol / expected[p]
              << " %)\n";
    EXPECT_NEAR(got, expected[p], tol) << label[p];
  }
  // Both procedures explain held-out data; the one-stage fit at least as well as the thesis's.
  EXPECT_GT(two.validation.pooled_nmse, 0.99);
  EXPECT_GT(one.validation.pooled_nmse, 0.999);
  EXPECT_GE(one.validation.pooled_nmse, two.validation.pooled_nmse);
}

INSTANTIATE_TEST_SUITE_P(
    BothJoints, Recovery,
    ::testing::Values(Case{models::JointId::elbow,
                           {"rs_60_0.1", "rs_60_0.2", "rs_60_0.3", "sw_60_0.2", "sw_60_0.3"},
                           {"rs_60_0.15", "sw_60_0.25"}},
                      Case{models::JointId::shoulder,
                           {"rs_60_0.1", "rs_60_0.3", "rs_60_0.5", "sw_60_0.3", "sw_60_0.5"},
                           {"rs_60_0.2", "sw_60_0.4"}}),
    [](const auto& info) { return std::string(models::to_string(info.param.joint)); });

TEST(Recovery, IsUnbiasedWhenTheDataFollowTheModel) {
  // Records built straight from the model: a current that is linear between its (jittered)
  // samples, the velocity from CVODES through the driver filter, then ADC-quantised. With no
  // driver lag to interpolate, the one-stage fit must land far inside the 1 % floor above.
  const auto truth = reference_truth().joint[1].motor;
  const MotorFitConfig config = load_motor_fit_config();
  std::vector<JointFitRecord> fit;
  for (int r = 0; r < 3; ++r) {
    RandomStream rng(derive_seed(11, std::to_string(r)));
    RandomSquarePulses pulses(0.4, 0.1 + 0.1 * r, 0.05, 0.5, 100 + r, 0.0, 1e9);
    JointFitRecord rec;
    rec.name = "model-" + std::to_string(r);
    double t = 0.0, i = 0.0;
    for (int k = 0; k < 4000; ++k) {
      rec.time_s.push_back(t);
      rec.current_A.push_back(i);
      t += 0.009 + 0.002 * rng.uniform();
      i += (pulses.current_A(t, 0.0) - i) * 0.25;  // a smooth, continuous current
    }
    JointSimulationOptions opt;
    opt.integrator.relative_tolerance = opt.integrator.absolute_tolerance = 1e-10;
    const auto sim = simulate_joint(truth, rec.time_s, rec.current_A, 0.0, 0.0, opt);
    for (double w : sim.omega_filtered_rad_s)
      rec.velocity_rad_s.push_back(0.61418 * std::round(w / 0.61418));
    rec.current_rate_A_s = current_rate_A_s(rec.time_s, rec.current_A);
    fit.push_back(std::move(rec));
  }
  const auto two = fit_joint_two_stage(models::JointId::elbow, fit, {}, config);
  const auto one = fit_joint_one_stage(models::JointId::elbow, fit, {}, config, &two.params.motor);
  const auto& m = one.params.motor;
  EXPECT_NEAR(m.torque_constant_Nm_per_A, truth.torque_constant_Nm_per_A,
              0.002 * truth.torque_constant_Nm_per_A);
  EXPECT_NEAR(m.friction.coulomb_Nm, truth.friction.coulomb_Nm, 0.002 * truth.friction.coulomb_Nm);
  EXPECT_NEAR(m.friction.sigma_s_per_rad, truth.friction.sigma_s_per_rad,
              0.005 * truth.friction.sigma_s_per_rad);
  EXPECT_NEAR(m.friction.viscous_Nm_s_per_rad, truth.friction.viscous_Nm_s_per_rad,
              0.02 * truth.friction.viscous_Nm_s_per_rad);
}

TEST(FitIntegrator, Rk4AgreesWithCvodes) {
  const MotorFitConfig config = load_motor_fit_config();
  const auto rec = logs("elbow", {"rs_60_0.3"}, config).front();
  const auto truth = reference_truth().joint[1].motor;
  for (bool filtered : {false, true}) {
    JointVelocitySimulation sim = config.simulation;
    sim.driver_filter = filtered;
    std::vector<double> rk(rec.time_s.size());
    simulate_joint_velocity(truth, rec.time_s.data(), rec.current_A.data(), rk.size(),
                            rec.velocity_rad_s[0], sim, rk.data());
    JointSimulationOptions opt;
    opt.hold = sim.hold;
    opt.integrator.relative_tolerance = 1e-10;
    opt.integrator.absolute_tolerance = 1e-10;
    const auto cv =
        simulate_joint(truth, rec.time_s, rec.current_A, rec.velocity_rad_s[0], 0.0, opt);
    const auto& ref = filtered ? cv.omega_filtered_rad_s : cv.omega_motor_rad_s;
    double worst = 0;
    for (std::size_t k = 0; k < rk.size(); ++k) worst = std::max(worst, std::abs(rk[k] - ref[k]));
    // 1e-3 rad/s: 600 times below the 0.614 rad/s ADC step of the logged velocity.
    EXPECT_LT(worst, 1e-3) << (filtered ? "filtered" : "motor speed");
  }
}

// The arm's MAP refit on the bundled two-joint logs: with the links the logs were simulated with,
// it finds the links' mass scale 1; with links configured a third too light (the real arm's case),
// it finds the scale that restores them, and the arm from the bench packs alone is poor before
// the refit and good after it, with no parameter at a bound.
TEST(ArmRecovery, TheMapRefitFindsTheLinksMassScale) {
  test::TempDir dir;
  const std::string d = kData.string();
  const MotorFitConfig config = load_motor_fit_config();
  std::string packs[2];
  const std::vector<std::string> fits[2] = {
      {"rs_60_0.1", "rs_60_0.3", "rs_60_0.5", "sw_60_0.3", "sw_60_0.5"},
      {"rs_60_0.1", "rs_60_0.2", "rs_60_0.3", "sw_60_0.2", "sw_60_0.3"}};
  for (int j = 0; j < 2; ++j) {
    JointFitRequest req;
    req.joint = static_cast<models::JointId>(j);
    const std::string name = models::to_string(req.joint);
    for (const auto& t : fits[j]) req.fit_logs.push_back(d + "/" + name + "/motor1_" + t + ".log");
    req.config = config;
    req.provenance = {"test", "test", "2026-12-15T00:00:00Z", {}};
    packs[j] = dir.write(name + ".json", run_joint_fit(req).pack.dump());
  }
  auto pair = [&](const char* t) {
    return d + "/both/motor2_" + t + ".log:" + d + "/both/motor1_" + t + ".log";
  };
  for (const double light : {1.0, 1.3}) {
    ArmRefitRequest arm;
    arm.shoulder_pack = packs[0];
    arm.elbow_pack = packs[1];
    arm.fit_pairs = {pair("both_square"), pair("both_sine")};
    arm.validate_pairs = {pair("both_square_2"), pair("both_sine_2")};
    arm.config = config;
    for (auto& l : arm.config.links.link) {
      l.mass_kg /= light;
      l.inertia_com_kg_m2 /= light;
    }
    arm.provenance = {"test", "test", "2026-12-15T00:00:00Z", {}};
    const nlohmann::json pack = run_arm_refit(arm).pack;
    const double mu =
        pack["parameters"]["links"][0]["m"].get<double>() / arm.config.links.link[0].mass_kg;
    std::printf(
        "links configured / %.1f: mass scale %.4f +- %.4f, NMSE before %.4f, after %.4f "
        "(validation %.4f)\n",
        light, mu, pack["std_error"]["links.mass_scale"].get<double>(),
        pack["fit"]["nmse_before_refit"].get<double>(), pack["fit"]["nmse"].get<double>(),
        pack["validation"]["nmse"].get<double>());
    EXPECT_NEAR(mu, light, 0.01 * light);
    EXPECT_GT(pack["fit"]["nmse"].get<double>(), 0.999);
    EXPECT_GT(pack["validation"]["nmse"].get<double>(), 0.999);
    EXPECT_TRUE(pack["at_bound"].empty()) << pack["at_bound"].dump();
    if (light > 1.0) {
      EXPECT_LT(pack["fit"]["nmse_before_refit"].get<double>(), 0.99);
    }
  }
}
