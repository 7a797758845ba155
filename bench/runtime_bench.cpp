// Tick time of the on-arm runtime (Google Benchmark; not a test): one 200 Hz controller tick, one
// EMG sample through the estimator's envelopes, one 100 Hz torque-estimate step.
#include <benchmark/benchmark.h>

#include <cmath>

#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/torque_estimator.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

ConfigPtr arm() {
  return load_arm_pack(
      models::seal_pack({{"format", "axo-pack"},
                         {"version", 1},
                         {"kind", "arm"},
                         {"parameters", models::to_json(ident::reference_truth())}}),
      "bench");
}

MuscleConfigPtr muscles() {
  nlohmann::json list = nlohmann::json::array();
  for (const char* name : {"biceps", "brachialis", "brachioradialis", "triceps"})
    list.push_back({{"name", name},
                    {"channel", {{"band", 0}, {"pod", 4}}},
                    {"C1", -0.62},
                    {"C2", -0.55},
                    {"A", 0.24},
                    {"d", 0.03},
                    {"L_max_mm", 581},
                    {"L_CE0_mm", 191},
                    {"L_ts_mm", 323},
                    {"F_CEmax", 4293},
                    {"xi", 0.95},
                    {"S_PE", 2.91},
                    {"S_SE", 1.61},
                    {"phi_m", 0.54},
                    {"phi_v", 0.75}});
  return load_muscle_pack(models::seal_pack({{"format", "axo-pack"},
                                             {"version", 1},
                                             {"kind", "muscle"},
                                             {"parameters",
                                              {{"model", "4-muscle"},
                                               {"emg_mode", "causal"},
                                               {"emg_rate_hz", 80},
                                               {"geometry", "excursion"},
                                               {"torque_rate_hz", 100},
                                               {"muscles", list}}}}),
                          "bench");
}

void BM_ControllerTick(benchmark::State& state) {
  ComputedTorqueController ctl(arm());
  ControllerInput in;
  in.enable = true;
  in.theta_rad = {0.5, 0.7};
  in.theta_ref_rad = {0.52, 0.75};
  double k = 0;
  for (auto _ : state) {
    in.dtheta_rad_s = {0.01 * std::sin(k), 0.02 * std::cos(k)};
    k += 0.001;
    benchmark::DoNotOptimize(ctl.tick(in));
  }
}

void BM_EstimatorEmgSample4Muscles(benchmark::State& state) {
  TorqueEstimator est(muscles());
  std::array<int, 8> pods{};
  double t = 0;
  for (auto _ : state) {
    pods[3] = static_cast<int>(t * 1e4) % 200 - 100;
    est.push_emg(0, t, pods);
    t += 0.0125;
  }
}

void BM_EstimatorGridStep4Muscles(benchmark::State& state) {
  TorqueEstimator est(muscles());
  std::array<int, 8> pods{};
  double t = 0;
  for (auto _ : state) {
    pods[3] = static_cast<int>(t * 1e4) % 200 - 100;
    est.push_emg(0, t, pods);
    benchmark::DoNotOptimize(est.grid_step(t, 60 + 30 * std::sin(t), 0));
    t += 0.01;
  }
}

}  // namespace

BENCHMARK(BM_ControllerTick);
BENCHMARK(BM_EstimatorEmgSample4Muscles);
BENCHMARK(BM_EstimatorGridStep4Muscles);
BENCHMARK_MAIN();
