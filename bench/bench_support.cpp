#include "bench_support.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <span>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/models/nmse.hpp"

namespace axo::bench {

using namespace axo::ident;
namespace fs = std::filesystem;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double validation_nmse(const FastMuscleObjective& obj, const CalibrationData& data,
                       const std::vector<double>& x) {
  if (obj.violation(x.data()) > 0) return NAN;
  std::vector<std::vector<double>> model;
  std::vector<std::span<const double>> ms, hs;
  for (std::size_t e = 0; e < data.exercises.size(); ++e)
    if (!data.exercises[e].fit) model.push_back(obj.torque(x, e));
  std::size_t k = 0;
  for (const auto& e : data.exercises) {
    if (e.fit) continue;
    ms.emplace_back(e.torque_Nm);
    hs.emplace_back(model[k++]);
  }
  return ms.empty() ? NAN : models::nmse_fitness_pooled(ms, hs);
}

double kernel_cost(const FastMuscleObjective& obj, const ReferenceMuscleObjective& p,
                   std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<std::vector<double>> xs;
  while (xs.size() < kObjectiveLanes) {
    std::vector<double> x(p.dimension());
    for (std::size_t d = 0; d < x.size(); ++d) x[d] = rng.uniform(p.lower()[d], p.upper()[d]);
    if (obj.violation(x.data()) == 0) xs.push_back(x);
  }
  std::vector<const double*> ptr;
  for (const auto& x : xs) ptr.push_back(x.data());
  const std::size_t grid = obj.fit_grid_samples();
  Evaluation out[kObjectiveLanes];
  int reps = 0;
  const auto t0 = Clock::now();
  while (since(t0) < 1.0 || reps < 3) {
    throw_if_stop_requested();
    obj.evaluate(ptr.data(), ptr.size(), out);
    ++reps;
  }
  return since(t0) * 1e9 /
         (static_cast<double>(reps) * static_cast<double>(kObjectiveLanes * grid * obj.muscles()));
}

std::optional<double> time_to(const std::vector<std::pair<double, double>>& trace, double level) {
  for (const auto& [t, v] : trace)
    if (v <= level) return t;
  return std::nullopt;
}

double seconds_per_call(const std::function<void()>& f) {
  f();  // warm (the pool's threads, the caches)
  int reps = 0;
  const auto t0 = Clock::now();
  while (since(t0) < 1.0 || reps < 3) {
    throw_if_stop_requested();
    f();
    ++reps;
  }
  return since(t0) / reps;
}

std::string bench_session(const std::string& work, const std::string& name,
                          const runtime::MuscleRuntimeConfig& truth,
                          const std::vector<SessionExerciseSpec>& exercises, std::uint64_t seed) {
  const fs::path dir = fs::path(work) / name;
  fs::create_directories(dir);
  const SyntheticSession s = simulate_session(truth, exercises, seed, "S-BENCH", true);
  for (const auto& [file, text] : s.files) write_file_atomically((dir / file).string(), text);
  return (dir / "session.json").string();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace axo::bench
