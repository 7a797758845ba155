// Our PSO: finds known minima, honours bounds and constraints, refuses bad settings naming them,
// and gives the same result for a seed whatever the thread count.
#include "axo/ident/optim/particle_swarm.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace axo::ident;

namespace {
Evaluation sphere(const std::vector<double>& x) {
  double s = 0;
  for (std::size_t d = 0; d < x.size(); ++d)
    s += (x[d] - 0.3 * static_cast<double>(d)) * (x[d] - 0.3 * static_cast<double>(d));
  return {s, 0.0};
}
}  // namespace

TEST(ParticleSwarm, FindsTheMinimumOfAShiftedSphere) {
  PsoSettings s;
  s.generations = 300;
  const PsoResult r =
      ParticleSwarm(s).minimize(sphere, std::vector<double>(5, -5.0), std::vector<double>(5, 5.0));
  for (std::size_t d = 0; d < 5; ++d) EXPECT_NEAR(r.x[d], 0.3 * static_cast<double>(d), 1e-4);
  EXPECT_EQ(r.evaluations, 25L * 301);
  EXPECT_EQ(r.best_per_generation.size(), 300u);
  for (std::size_t g = 1; g < r.best_per_generation.size(); ++g)
    EXPECT_LE(r.best_per_generation[g], r.best_per_generation[g - 1]);  // the best never worsens
}

TEST(ParticleSwarm, StaysInsideTheBoundsAndFindsTheBoundaryOptimum) {
  PsoSettings s;
  s.generations = 200;
  // Minimum of the sphere at (0, 0.3) lies outside [1, 2] x [1, 2]: the answer is the corner (1,
  // 1).
  bool inside = true;
  const PsoResult r = ParticleSwarm(s).minimize(
      [&](const std::vector<double>& x) {
        inside = inside && x[0] >= 1 && x[0] <= 2 && x[1] >= 1 && x[1] <= 2;
        return sphere(x);
      },
      {1.0, 1.0}, {2.0, 2.0});
  EXPECT_TRUE(inside);
  EXPECT_NEAR(r.x[0], 1.0, 1e-9);
  EXPECT_NEAR(r.x[1], 1.0, 1e-9);
}

TEST(ParticleSwarm, DebsRulesSatisfyAConstraint) {
  // min x + y subject to x^2 + y^2 >= 2 (g = 2 - x^2 - y^2 <= 0) on [0, 3]^2: optimum on the
  // circle, at (sqrt 2, 0) or (0, sqrt 2), objective sqrt 2.
  PsoSettings s;
  s.generations = 400;
  const PsoResult r = ParticleSwarm(s).minimize(
      [](const std::vector<double>& x) {
        return Evaluation{x[0] + x[1], std::max(0.0, 2.0 - x[0] * x[0] - x[1] * x[1])};
      },
      {0.0, 0.0}, {3.0, 3.0});
  EXPECT_EQ(r.best.violation, 0.0);
  EXPECT_NEAR(r.best.objective, std::sqrt(2.0), 1e-3);
  EXPECT_TRUE(better({5, 0}, {1, 0.1}));    // feasible beats infeasible
  EXPECT_TRUE(better({9, 0.1}, {1, 0.2}));  // less violation wins
}

TEST(ParticleSwarm, SameSeedSameResultWhateverTheThreadCount) {
  PsoSettings s;
  s.generations = 50;
  s.seed = 42;
  const auto lo = std::vector<double>(6, -2.0), hi = std::vector<double>(6, 2.0);
  auto rosen = [](const std::vector<double>& x) {
    double f = 0;
    for (std::size_t d = 0; d + 1 < x.size(); ++d)
      f += 100 * std::pow(x[d + 1] - x[d] * x[d], 2) + std::pow(1 - x[d], 2);
    return Evaluation{f, 0.0};
  };
  const PsoResult one = ParticleSwarm(s).minimize(rosen, lo, hi);
  s.threads = 4;
  const PsoResult four = ParticleSwarm(s).minimize(rosen, lo, hi);
  EXPECT_EQ(one.x, four.x);  // bit for bit
  EXPECT_EQ(one.best_per_generation, four.best_per_generation);
  s.seed = 43;
  EXPECT_NE(ParticleSwarm(s).minimize(rosen, lo, hi).x, one.x);
}

TEST(ParticleSwarm, RefusesBadSettingsNamingThem) {
  auto message = [](PsoSettings s) {
    try {
      ParticleSwarm p(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  PsoSettings s;
  s.particles = 1;
  EXPECT_EQ(message(s), "ParticleSwarm: particles must be at least 2, got 1");
  s = {};
  s.omega = 1.5;
  EXPECT_EQ(message(s).substr(0, 37), "ParticleSwarm: omega must lie in (0, ");
  s = {};
  s.neighbours = 25;
  EXPECT_EQ(message(s), "ParticleSwarm: neighbours must lie in [1, particles), got 25");
  s = {};
  s.threads = 0;
  EXPECT_EQ(message(s), "ParticleSwarm: threads must be at least 1, got 0");
  EXPECT_THROW(ParticleSwarm({}).minimize(sphere, {1.0}, {0.0}), std::invalid_argument);
}

TEST(ParticleSwarm, BatchedEvaluationGivesTheSameSwarmForAnyBatchAndThreadCount) {
  PsoSettings s;
  s.generations = 40;
  s.seed = 17;
  const std::vector<double> lo(4, -3.0), hi(4, 3.0);
  const PsoResult one = ParticleSwarm(s).minimize(sphere, lo, hi);
  for (std::size_t batch : {1u, 3u, 8u, 25u})
    for (int threads : {1, 2, 3}) {
      s.threads = threads;
      const PsoResult r = ParticleSwarm(s).minimize(
          [](const double* const* x, std::size_t count, Evaluation* out) {
            for (std::size_t k = 0; k < count; ++k)
              out[k] = sphere(std::vector<double>(x[k], x[k] + 4));
          },
          batch, lo, hi);
      EXPECT_EQ(r.x, one.x) << "batch " << batch << ", threads " << threads;
      EXPECT_EQ(r.best_per_generation, one.best_per_generation);
    }
  EXPECT_THROW(
      ParticleSwarm(s).minimize([](const double* const*, std::size_t, Evaluation*) {}, 0, lo, hi),
      std::invalid_argument);
}
