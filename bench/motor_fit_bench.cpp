// Benchmarks of the motor fits on the bundled dataset (Google Benchmark; not a test):
// a whole single-joint fit of five 60 s logs, its parts, and the full-arm refit.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "axo/ident/motor/arm_refit.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"

using namespace axo::ident;

namespace {

const std::string kData = std::string(AXO_BENCH_SOURCE_DIR) + "/datasets/synthetic/";

std::vector<JointFitRecord> elbow_fit_logs(const MotorFitConfig& c) {
  std::vector<JointFitRecord> out;
  for (const char* t : {"rs_60_0.1", "rs_60_0.2", "rs_60_0.3", "sw_60_0.2", "sw_60_0.3"})
    out.push_back(prepare_joint_record(
        read_motor_log(kData + "elbow/motor1_" + t + ".log", AngleUnitChoice::degrees),
        axo::models::JointId::elbow, c));
  return out;
}

void BM_TwoStageFit_Elbow5x60s(benchmark::State& state) {
  const MotorFitConfig c = load_motor_fit_config();
  const auto logs = elbow_fit_logs(c);
  for (auto _ : state)
    benchmark::DoNotOptimize(fit_joint_two_stage(axo::models::JointId::elbow, logs, {}, c));
}

void BM_TwoPlusOneStageFit_Elbow5x60s(benchmark::State& state) {
  const MotorFitConfig c = load_motor_fit_config();
  const auto logs = elbow_fit_logs(c);
  for (auto _ : state) {
    const auto two = fit_joint_two_stage(axo::models::JointId::elbow, logs, {}, c);
    benchmark::DoNotOptimize(
        fit_joint_one_stage(axo::models::JointId::elbow, logs, {}, c, &two.params.motor));
  }
}

void BM_CvodesScore_Elbow5x60s(benchmark::State& state) {
  const MotorFitConfig c = load_motor_fit_config();
  const auto logs = elbow_fit_logs(c);
  const auto truth = reference_truth().joint[1].motor;
  for (auto _ : state) benchmark::DoNotOptimize(score_joint(truth, logs, c.simulation));
}

void BM_ArmRefit_Bundled(benchmark::State& state) {
  const MotorFitConfig c = load_motor_fit_config();
  const auto fit = load_arm_records(
      {kData + "both/motor2_both_square.log:" + kData + "both/motor1_both_square.log",
       kData + "both/motor2_both_sine.log:" + kData + "both/motor1_both_sine.log"},
      AngleUnitChoice::degrees, c);
  const auto start = reference_truth();
  for (auto _ : state) benchmark::DoNotOptimize(refit_arm(start, fit, {}, c));
}

}  // namespace

BENCHMARK(BM_TwoStageFit_Elbow5x60s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoPlusOneStageFit_Elbow5x60s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CvodesScore_Elbow5x60s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArmRefit_Bundled)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
