// The velocity channel's zero is estimated from each log, not assumed: on simulated bench logs
// whose velocity channel reads 0, -1.535 and +0.9 rad/s at rest, the one-stage fit (through the
// screening path of axo-fit-motor) recovers the identifiable quantities k_t/J, b/J, tau_c/J and
// sigma within three standard errors (at least 0.5 %, see below) on both joints, and each log's
// estimated zero lies within one ADC count of the truth. Within 5 % too, except where the honest
// standard error itself is larger than 5 % / 3: the elbow's viscous b/J (its viscous torque is a
// few per cent of its Coulomb torque at these speeds; five 60 s logs give it a 10 % standard error,
// and this seed's logs land 6.5 % low, the same for every zero: the offset is handled, the noise is
// not).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "support/process.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

struct OffsetCase {
  models::JointId joint;
  double zero_rad_s;
};

std::string case_name(const ::testing::TestParamInfo<OffsetCase>& info) {
  const double z = info.param.zero_rad_s;
  return std::string(models::to_string(info.param.joint)) + "_" +
         (z == 0  ? "zero"
          : z < 0 ? "minus_1_535"
                  : "plus_0_9");
}

/// The bundled plan's fit tests of `joint`, simulated through `meas` (plan seed `plan_seed`, test
/// seeds from `first_seed` + 1), written into `dir` and prepared as axo-fit-motor prepares them.
std::vector<PreparedLog> simulated_fit_logs(models::JointId joint, const MeasurementModel& meas,
                                            std::uint64_t plan_seed, std::uint64_t first_seed,
                                            const axo::test::TempDir& dir,
                                            const MotorFitConfig& config) {
  const models::ArmParameters truth = reference_truth();
  std::vector<PreparedLog> out;
  std::uint64_t seed = first_seed;
  for (const DatasetEntry& e : bundled_dataset_plan(truth, plan_seed)) {
    if (e.folder != models::to_string(joint) || e.role != "fit") continue;
    const SyntheticTest t =
        simulate_bench_test(truth.joint[static_cast<int>(joint)].motor, e.bench, meas, ++seed);
    out.push_back(prepare_joint_log(dir.write("motor1_" + t.name + ".log", t.motor1_log), joint,
                                    config, LogRole::fit));
  }
  return out;
}

/// k_t/J, b/J, tau_c/J and sigma of `one` against `truth`: within three standard errors (the
/// larger of the covariance's and the between-log one), at least `floor` relative, and within 5 %
/// wherever three standard errors are below it.
void expect_recovered(const OneStageResult& one, const models::JointMotor<double>& truth,
                      const std::string& tag, double floor) {
  const double J = truth.inertia_motor_side_kg_m2;
  const double expected[4] = {truth.torque_constant_Nm_per_A / J,
                              truth.friction.viscous_Nm_s_per_rad / J,
                              truth.friction.coulomb_Nm / J, truth.friction.sigma_s_per_rad};
  const double scale[4] = {1 / J, 1 / J, 1 / J, 1};
  const char* label[4] = {"k_t/J", "b/J", "tau_c/J", "sigma"};
  for (int p = 0; p < 4; ++p) {
    const ParameterEstimate& e = one.stats.parameters[p];
    ASSERT_TRUE(e.std_error) << label[p];
    const double se = std::max(*e.std_error, e.between_logs_std_error.value_or(0.0)) * scale[p];
    const double got = e.value * scale[p];
    std::printf("%s: %-7s %.6g vs truth %.6g (%+.2f %%, %.1f standard errors)\n", tag.c_str(),
                label[p], got, expected[p], 100 * (got / expected[p] - 1),
                std::abs(got - expected[p]) / se);
    EXPECT_NEAR(got, expected[p], std::max(3 * se, floor * expected[p])) << tag << " " << label[p];
    if (3 * se < 0.05 * expected[p]) {
      EXPECT_NEAR(got, expected[p], 0.05 * expected[p]) << tag << " " << label[p];
    }
  }
}

}  // namespace

class OffsetRecovery : public ::testing::TestWithParam<OffsetCase> {};

TEST_P(OffsetRecovery, ParametersAndEachLogsZero) {
  const OffsetCase c = GetParam();
  const models::ArmParameters truth = reference_truth();
  MeasurementModel meas;
  // The zero code that reads `zero_rad_s` at rest (mid-scale 511.5 reads 0).
  meas.velocity_zero_code = 511.5 + c.zero_rad_s / meas.velocity_step_rad_s;
  const std::string joint = models::to_string(c.joint);
  axo::test::TempDir dir;
  const MotorFitConfig config = load_motor_fit_config();  // configured zero: -1.53545
  const std::vector<PreparedLog> prepared =
      simulated_fit_logs(c.joint, meas, 20261215, 7, dir, config);
  ASSERT_GE(prepared.size(), 3u);
  for (const auto& p : prepared) {
    EXPECT_EQ(p.screening.velocity_zero.method, "angle") << p.screening.path;
    EXPECT_NEAR(p.screening.velocity_zero.rad_s, c.zero_rad_s, meas.velocity_step_rad_s)
        << p.screening.path;
    // A zero a count or more from the configuration is reported.
    const bool far =
        std::abs(c.zero_rad_s - config.velocity_zero_offset_rad_s) > 1.5 * meas.velocity_step_rad_s;
    if (far) {
      EXPECT_FALSE(p.screening.velocity_zero.warning.empty());
    }
  }
  const auto fit = records_of(prepared);
  const JointFitResult two = fit_joint_two_stage(c.joint, fit, {}, config);
  const OneStageResult one = fit_joint_one_stage(c.joint, fit, {}, config, &two.params.motor);

  // Three standard errors, floored at 0.5 % for the one bias the fit cannot avoid on these logs:
  // a first-order hold of samples of the driver's exponentially lagged current (about 0.2-0.3 %
  // on k_t/J; Recovery.IsUnbiasedWhenTheDataFollowTheModel shows the fitter itself unbiased).
  char tag[64];
  std::snprintf(tag, sizeof tag, "%s, zero %+.3f rad/s", joint.c_str(), c.zero_rad_s);
  expect_recovered(one, truth.joint[static_cast<int>(c.joint)].motor, tag, 0.005);
}

INSTANTIATE_TEST_SUITE_P(SimulatedZeros, OffsetRecovery,
                         ::testing::Values(OffsetCase{models::JointId::elbow, 0.0},
                                           OffsetCase{models::JointId::elbow, -1.53545},
                                           OffsetCase{models::JointId::elbow, 0.9},
                                           OffsetCase{models::JointId::shoulder, 0.0},
                                           OffsetCase{models::JointId::shoulder, -1.53545},
                                           OffsetCase{models::JointId::shoulder, 0.9}),
                         case_name);

// The current monitor's lag is identified, not assumed: on simulated bench logs whose lag is in
// the driver's monitor only (the motor follows the command at once, the log shows it 31.8 ms
// late, as the real logs suggest), the one-stage fit finds the time constant and still recovers
// the identifiable quantities; on logs whose lag is in the motor it finds none (the bundled
// dataset, tests/motor_fit_test).
class MonitorLagRecovery : public ::testing::TestWithParam<models::JointId> {};

TEST_P(MonitorLagRecovery, TimeConstantAndParameters) {
  const models::JointId joint = GetParam();
  const models::ArmParameters truth = reference_truth();
  MeasurementModel meas;
  meas.current_lag_in_monitor = true;
  meas.driver_current_lag_s = 0.0318;
  axo::test::TempDir dir;
  const MotorFitConfig config = load_motor_fit_config();
  const std::vector<PreparedLog> prepared =
      simulated_fit_logs(joint, meas, 20261216, 40, dir, config);
  const auto fit = records_of(prepared);
  const JointFitResult two = fit_joint_two_stage(joint, fit, {}, config);
  const OneStageResult one = fit_joint_one_stage(joint, fit, {}, config, &two.params.motor);
  std::printf("%s: monitor time constant %.4f s (truth 0.0318)\n", models::to_string(joint),
              one.monitor_tau_s);
  EXPECT_NEAR(one.monitor_tau_s, 0.0318, 0.1 * 0.0318);
  const auto& m = truth.joint[static_cast<int>(joint)].motor;
  expect_recovered(one, m, models::to_string(joint), 0.0);
  const double J = m.inertia_motor_side_kg_m2;
  // The thesis's procedure, driven by the logged current as it is, is misled by the lag: its k_t/J
  // comes out high (the real logs' 160 % of the datasheet).
  EXPECT_GT(two.params.motor.torque_constant_Nm_per_A / J, 1.1 * m.torque_constant_Nm_per_A / J);
}

INSTANTIATE_TEST_SUITE_P(BothJoints, MonitorLagRecovery,
                         ::testing::Values(models::JointId::elbow, models::JointId::shoulder),
                         [](const auto& info) {
                           return std::string(models::to_string(info.param));
                         });
