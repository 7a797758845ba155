// Tick time of the on-arm runtime (Google Benchmark; not a test): one 200 Hz controller tick, one
// EMG sample through the estimator's envelopes, one 100 Hz torque-estimate step.
#include <benchmark/benchmark.h>

#include <cmath>

#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/models/pack/pack_envelope.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/torque_estimator.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

ConfigPtr arm() {
  models::PackEnvelope e;
  e.kind = models::PackKind::arm;
  return load_arm_pack(models::seal(e, {{"parameters", models::to_json(ident::reference_truth())}}),
                       "bench");
}

MuscleConfigPtr muscles() {
  // Four muscles with the thesis's biceps values (docs/reference/model.md#reference-values).
  const double biceps[13] = {-0.62, -0.55, 0.24, 0.03, 581,  191, 323,
                             4293,  0.95,  2.91, 1.61, 0.54, 0.75};
  models::MuscleSetParameters p;
  p.model = "4-muscle";
  p.emg_rate_Hz = 80;
  for (models::Muscle m : {models::Muscle::biceps, models::Muscle::brachialis,
                           models::Muscle::brachioradialis, models::Muscle::triceps})
    p.muscles.push_back({{m, models::hill_parameters_from(biceps)}, 0, 4});
  models::PackEnvelope e;
  e.kind = models::PackKind::muscle;
  return load_muscle_pack(models::seal(e, {{"parameters", models::to_json(p)}}), "bench");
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

/// EMG samples at 80 Hz into the 4-muscle estimator; with `grid`, also a 100 Hz grid step after
/// each (the torque estimate at a moving elbow angle).
void estimator_loop(benchmark::State& state, bool grid) {
  TorqueEstimator est(muscles());
  std::array<int, 8> pods{};
  double t = 0;
  for (auto _ : state) {
    pods[3] = static_cast<int>(t * 1e4) % 200 - 100;
    est.push_emg(0, t, pods);
    if (grid) benchmark::DoNotOptimize(est.grid_step(t, 60 + 30 * std::sin(t), 0));
    t += grid ? 0.01 : 0.0125;
  }
}

void BM_EstimatorEmgSample4Muscles(benchmark::State& state) { estimator_loop(state, false); }
void BM_EstimatorGridStep4Muscles(benchmark::State& state) { estimator_loop(state, true); }

}  // namespace

BENCHMARK(BM_ControllerTick);
BENCHMARK(BM_EstimatorEmgSample4Muscles);
BENCHMARK(BM_EstimatorGridStep4Muscles);
BENCHMARK_MAIN();
