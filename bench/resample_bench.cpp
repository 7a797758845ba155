// The thesis EMG mode's Fourier resampling: the FFT path (Eigen's FFT, Bluestein for
// lengths with a large prime factor) against the direct O(N num) transform it replaced, on a 60 s
// Myo recording (200 Hz -> 100 Hz) and on a length that is prime.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "axo/ident/muscle/fourier_resample.hpp"

namespace {

std::vector<double> recording(std::size_t n) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = noise(rng);
  return x;
}

void BM_FftResample(benchmark::State& state) {
  const auto x = recording(static_cast<std::size_t>(state.range(0)));
  const auto num = static_cast<std::size_t>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(axo::ident::fourier_resample(x, num));
}

void BM_DirectResample(benchmark::State& state) {
  const auto x = recording(static_cast<std::size_t>(state.range(0)));
  const auto num = static_cast<std::size_t>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(axo::ident::fourier_resample_direct(x, num));
}

// 60 s at the Myo's 200 Hz to the 100 Hz grid; 12007 samples (prime) to 6004.
BENCHMARK(BM_FftResample)->Args({12000, 6000})->Args({12007, 6004})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirectResample)
    ->Args({12000, 6000})
    ->Args({12007, 6004})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
