// The thesis EMG mode's Fourier resampling (libident): against the golden grid vector and a closed
// form.
#include "axo/ident/muscle/fourier_resample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/golden.hpp"

TEST(ThesisMode, FourierResampleAndEnvelopeMatchTheGridVector) {
  AXO_REQUIRE_SHARED("spec/vectors/emg_chain_grid.csv");
  const auto dir = axo::test::shared_dir() / "spec/vectors";
  const auto params = axo::test::read_json(dir / "emg_chain_params.json");
  const double fs = params["fs_used_hz"];
  const auto stream = axo::test::read_columns(dir / "emg_chain_stream.csv");
  const auto grid = axo::test::read_columns(dir / "emg_chain_grid.csv");
  const auto [times, psi] =
      axo::ident::thesis_mode_envelope(stream.at("t_rel_s"), stream.at("emg"), fs);
  EXPECT_EQ(psi.size(), params["num_resampled"].get<std::size_t>());
  double scale = 0;
  for (double v : grid.at("psi_thesis")) scale = std::max(scale, std::abs(v));
  std::size_t next = 0;
  double held = 0.0;
  for (std::size_t g = 0; g < grid.at("grid_rel_s").size(); ++g) {
    const double t = grid.at("grid_rel_s")[g];
    while (next < times.size() && times[next] <= t) held = psi[next++];
    EXPECT_NEAR(held, grid.at("psi_thesis")[g], 1e-9 * scale) << g;
  }
}

TEST(ThesisMode, ResampleKeepsABandLimitedSine) {
  // Closed form: a sine well below both Nyquist rates is resampled exactly.
  std::vector<double> x(200);
  for (std::size_t n = 0; n < x.size(); ++n)
    x[n] = std::sin(2 * std::numbers::pi * 3.0 * n / 200.0);
  const auto y = axo::ident::fourier_resample(x, 300);
  for (std::size_t m = 0; m < y.size(); ++m)
    EXPECT_NEAR(y[m], std::sin(2 * std::numbers::pi * 3.0 * m / 300.0), 1e-12);
}

TEST(ThesisMode, FftResampleEqualsTheDefinitionForEveryKindOfLength) {
  // Even and odd, up and down, smooth lengths (kissfft directly) and lengths with a large prime
  // factor (Bluestein: 1009 and 2003 are prime, 1234 = 2 x 617, 4 x 67 = 268).
  const std::vector<std::pair<std::size_t, std::size_t>> cases = {
      {1000, 500},  {1000, 1500}, {999, 500}, {1009, 500}, {500, 1009}, {1234, 617},
      {2003, 1001}, {268, 269},   {7, 3},     {3, 7},      {1, 4},      {600, 600}};
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const auto& [nx, num] : cases) {
    std::vector<double> x(nx);
    for (double& v : x) v = noise(rng);
    const auto fast = axo::ident::fourier_resample(x, num);
    const auto slow = axo::ident::fourier_resample_direct(x, num);
    ASSERT_EQ(fast.size(), num);
    for (std::size_t m = 0; m < num; ++m)
      ASSERT_NEAR(fast[m], slow[m], 1e-9) << nx << " -> " << num << " at " << m;
  }
}
