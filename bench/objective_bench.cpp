// The calibration objective's cost per (Kin-Com-grid sample x muscle), reference path against the
// batched kernel, on the bundled wearer; and the polish's forward-difference Jacobian at
// one point, every moved point simulated whole against each from its own muscle's share alone
// (one thread each).
#include <benchmark/benchmark.h>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"

using namespace axo::ident;

namespace {

struct Fixture {
  CalibrationData data;
  std::vector<std::vector<double>> xs;
  std::size_t grid = 0;
  explicit Fixture(const std::string& model) {
    data = load_calibration_data(
        std::string(AXO_BENCH_SOURCE_DIR) + "/datasets/synthetic/wearer/session.json",
        thesis_muscle_model(model));
    const ReferenceMuscleObjective p(data);
    RandomStream rng(3);
    while (xs.size() < kObjectiveLanes) {
      std::vector<double> x(p.dimension());
      for (std::size_t d = 0; d < x.size(); ++d) x[d] = rng.uniform(p.lower()[d], p.upper()[d]);
      if (p(x).violation == 0) xs.push_back(x);
    }
    for (const auto& e : data.exercises)
      if (e.fit) grid += e.psi.size();
  }
};

Fixture& fixture(const std::string& model) {
  static Fixture two("2-muscle"), four("4-muscle");
  return model == "2-muscle" ? two : four;
}

void BM_Reference(benchmark::State& state, const std::string& model) {
  Fixture& f = fixture(model);
  const ReferenceMuscleObjective p(f.data);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p(f.xs[k++ % f.xs.size()]));
  state.counters["ns_per_sample_muscle"] = benchmark::Counter(
      static_cast<double>(f.grid * f.data.setup.muscles.size()) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Kernel(benchmark::State& state, const std::string& model) {
  Fixture& f = fixture(model);
  const FastMuscleObjective obj(f.data);
  std::vector<const double*> ptr;
  for (const auto& x : f.xs) ptr.push_back(x.data());
  Evaluation out[kObjectiveLanes];
  for (auto _ : state) {
    obj.evaluate(ptr.data(), ptr.size(), out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["ns_per_sample_muscle"] = benchmark::Counter(
      static_cast<double>(f.grid * f.data.setup.muscles.size() * kObjectiveLanes) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// One Jacobian of the polish at the first point, with the polish's steps
/// (one_sided_difference_steps: every free parameter, the delays held).
void BM_Jacobian(benchmark::State& state, const std::string& model, bool whole) {
  Fixture& f = fixture(model);
  const FastMuscleObjective obj(f.data);
  const MuscleOptimizerAdaptor problem(obj, f.data.setup);
  const std::vector<double>& x = f.xs[0];
  const auto [columns, steps] = difference_columns(problem, x);
  std::vector<double> r(obj.fit_samples());
  std::vector<std::vector<double>> J(columns.size(), std::vector<double>(obj.fit_samples()));
  std::vector<double*> out;
  for (auto& c : J) out.push_back(c.data());
  for (auto _ : state) {
    if (whole)
      problem.LeastSquaresProblem::residuals_and_differences(x.data(), columns, steps, r.data(),
                                                             out, 1);
    else
      problem.residuals_and_differences(x.data(), columns, steps, r.data(), out, 1);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["columns"] = static_cast<double>(columns.size());
}

}  // namespace

BENCHMARK_CAPTURE(BM_Jacobian, two_whole_points, std::string("2-muscle"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Jacobian, two_muscle_shares, std::string("2-muscle"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Jacobian, four_whole_points, std::string("4-muscle"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Jacobian, four_muscle_shares, std::string("4-muscle"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Reference, two, std::string("2-muscle"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Reference, four, std::string("4-muscle"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Kernel, two, std::string("2-muscle"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Kernel, four, std::string("4-muscle"))->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
