// Our CMA-ES: finds known minima (shifted ellipsoid, Rosenbrock), honours bounds and constraints
// by Deb's rules, refuses bad settings naming them, and is deterministic for a seed whatever the
// thread count.
#include "axo/ident/optim/cma_es.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

using namespace axo::ident;

namespace {
void ellipsoid(const double* const* x, std::size_t count, Evaluation* out) {
  for (std::size_t k = 0; k < count; ++k) {
    double s = 0;
    for (int d = 0; d < 6; ++d) s += std::pow(10.0, d) * (x[k][d] - 0.1 * d) * (x[k][d] - 0.1 * d);
    out[k] = {s, 0.0};
  }
}
}  // namespace

TEST(CmaEs, FindsTheMinimumOfAnIllConditionedEllipsoid) {
  CmaEsSettings s;
  s.max_evaluations = 6000;
  const CmaEsResult r =
      CmaEs(s).minimize(ellipsoid, 4, std::vector<double>(6, -2.0), std::vector<double>(6, 2.0));
  for (int d = 0; d < 6; ++d) EXPECT_NEAR(r.x[d], 0.1 * d, 1e-3) << d;
  EXPECT_LE(r.evaluations, 6000 + 64);
}

TEST(CmaEs, SolvesRosenbrockInsideTheBounds) {
  CmaEsSettings s;
  s.max_evaluations = 20000;
  const CmaEsResult r = CmaEs(s).minimize(
      [](const double* const* x, std::size_t count, Evaluation* out) {
        for (std::size_t k = 0; k < count; ++k) {
          double f = 0;
          for (int d = 0; d < 3; ++d)
            f += 100 * std::pow(x[k][d + 1] - x[k][d] * x[k][d], 2) + std::pow(1 - x[k][d], 2);
          out[k] = {f, 0.0};
        }
      },
      8, std::vector<double>(4, -3.0), std::vector<double>(4, 3.0));
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(r.x[d], 1.0, 1e-3);
}

TEST(CmaEs, ConstrainedOptimumOnTheConstraint) {
  // min x0 + x1 subject to x0^2 + x1^2 >= 1 (g = 1 - |x|^2 <= 0), in [0, 2]^2: the optimum is
  // (1, 0) or (0, 1), objective 1.
  CmaEsSettings s;
  s.max_evaluations = 8000;
  const CmaEsResult r = CmaEs(s).minimize(
      [](const double* const* x, std::size_t count, Evaluation* out) {
        for (std::size_t k = 0; k < count; ++k)
          out[k] = {x[k][0] + x[k][1], std::max(0.0, 1 - x[k][0] * x[k][0] - x[k][1] * x[k][1])};
      },
      4, {0.0, 0.0}, {2.0, 2.0});
  EXPECT_EQ(r.best.violation, 0.0);
  EXPECT_NEAR(r.best.objective, 1.0, 1e-3);
}

TEST(CmaEs, SameResultForAnyThreadCount) {
  CmaEsSettings s;
  s.max_evaluations = 1500;
  s.seed = 4;
  const CmaEsResult a =
      CmaEs(s).minimize(ellipsoid, 4, std::vector<double>(6, -2.0), std::vector<double>(6, 2.0));
  s.threads = 3;
  const CmaEsResult b =
      CmaEs(s).minimize(ellipsoid, 4, std::vector<double>(6, -2.0), std::vector<double>(6, 2.0));
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.best_per_generation, b.best_per_generation);
}

TEST(CmaEs, RefusesBadSettingsNamingThem) {
  auto msg = [](CmaEsSettings s) {
    try {
      CmaEs{s};
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CmaEsSettings s;
  s.population = 1;
  EXPECT_NE(msg(s).find("population"), std::string::npos);
  s = {};
  s.initial_step = 0;
  EXPECT_NE(msg(s).find("initial_step"), std::string::npos);
  s = {};
  s.threads = 0;
  EXPECT_NE(msg(s).find("threads"), std::string::npos);
  s = {};
  s.max_evaluations = 0;
  EXPECT_NE(msg(s).find("max_evaluations"), std::string::npos);
  EXPECT_THROW(CmaEs(CmaEsSettings{}).minimize(ellipsoid, 4, {0.0}, {0.0}), std::invalid_argument);
}

TEST(CmaEs, AStoppedRunResumedFromItsStateEndsExactlyLikeAnUninterruptedOne) {
  // Small populations and an early step collapse so that the budget spans several IPOP restarts:
  // the stops fall inside the first restart, inside a later one, and at the very first generation.
  CmaEsSettings s;
  s.max_evaluations = 3000;
  s.population = 8;
  s.stall_generations = 15;
  s.min_step = 1e-3;  // the step collapses early: a restart every few hundred evaluations
  s.seed = 11;
  const std::vector<double> lo(6, -2.0), hi(6, 2.0);
  const CmaEsResult whole = CmaEs(s).minimize(ellipsoid, 4, lo, hi);
  ASSERT_GE(whole.restarts, 1);
  for (const long stop_after : {0L, 400L, 2000L}) {
    std::atomic<bool> stop{false};
    const CmaEsResult first = CmaEs(s).minimize(ellipsoid, 4, lo, hi,
                                                [&](long evaluations, const Evaluation&) {
                                                  if (evaluations >= stop_after) stop = true;
                                                },
                                                {&stop, nullptr, {}});
    ASSERT_TRUE(first.interrupted);
    EXPECT_LT(first.evaluations, whole.evaluations);
    const nlohmann::json state = nlohmann::json::parse(first.state.dump());  // as from a file
    const CmaEsResult rest = CmaEs(s).minimize(ellipsoid, 4, lo, hi, {}, {nullptr, &state, {}});
    EXPECT_FALSE(rest.interrupted);
    EXPECT_EQ(rest.x, whole.x) << "stopped after " << stop_after;
    EXPECT_EQ(rest.best.objective, whole.best.objective);
    EXPECT_EQ(rest.evaluations, whole.evaluations);
    EXPECT_EQ(rest.restarts, whole.restarts);
    EXPECT_EQ(rest.best_per_generation, whole.best_per_generation);
  }
}

TEST(CmaEs, APriorNearTheOptimumStartsTheFirstGenerationInItsBasin) {
  // A multimodal function (Rastrigin, 4-D, in [-5, 5], global minimum at (1, 1, 1, 1)): with a
  // prior 0.1 off in every coordinate (f = 4 (0.01 + 10 (1 - cos 0.2 pi)) = 7.7 there) and steps
  // of 0.1, the first generation is drawn around the prior, inside the global basin; from a
  // random start it is not. The run then converges to the global minimum.
  const auto rastrigin = [](const double* const* x, std::size_t count, Evaluation* out) {
    for (std::size_t k = 0; k < count; ++k) {
      double f = 40;
      for (int d = 0; d < 4; ++d) {
        const double u = x[k][d] - 1.0;  // global minimum at (1, 1, 1, 1)
        f += u * u - 10 * std::cos(2 * M_PI * u);
      }
      out[k] = {f, 0.0};
    }
  };
  const std::vector<double> lo(4, -5.0), hi(4, 5.0);
  CmaEsSettings s;
  s.population = 16;
  s.max_evaluations = 16;  // one generation
  const double random_first = CmaEs(s).minimize(rastrigin, 8, lo, hi).best.objective;
  s.initial_mean = std::vector<double>(4, 1.1);
  s.initial_steps = std::vector<double>(4, 0.1);
  const double prior_first = CmaEs(s).minimize(rastrigin, 8, lo, hi).best.objective;
  EXPECT_LT(prior_first, 12.0);  // 7.7 at the mean; a uniform point in [-5, 5]^4 averages 75
  EXPECT_LT(prior_first, random_first);
  s.max_evaluations = 4000;
  const CmaEsResult near = CmaEs(s).minimize(rastrigin, 8, lo, hi);
  EXPECT_NEAR(near.best.objective, 0.0, 1e-6);
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(near.x[d], 1.0, 1e-3);
  // Wrong sizes are refused, naming the setting.
  s.initial_steps = {0.1};
  try {
    (void)CmaEs(s).minimize(rastrigin, 8, lo, hi);
    ADD_FAILURE() << "accepted 1 step for 4 coordinates";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_steps"), std::string::npos) << e.what();
  }
}

TEST(CmaEs, RunsCutByTheirBudgetRestartAndEachGivesItsBestToThePolish) {
  // run_evaluations 600 of 3000: five runs of the same population (not doubled: none converged),
  // each run's best kept; stopped inside the third run and resumed, the same result.
  CmaEsSettings s;
  s.max_evaluations = 3000;
  s.population = 12;
  s.run_evaluations = 600;
  s.seed = 3;
  const std::vector<double> lo(6, -2.0), hi(6, 2.0);
  const CmaEsResult whole = CmaEs(s).minimize(ellipsoid, 4, lo, hi);
  EXPECT_EQ(whole.restarts, 4);
  ASSERT_EQ(whole.restart_best.size(), 5u);
  for (const auto& x : whole.restart_best) EXPECT_EQ(x.size(), 6u);
  std::atomic<bool> stop{false};
  const CmaEsResult first =
      CmaEs(s).minimize(ellipsoid, 4, lo, hi, [&](long e, const Evaluation&) { stop = e >= 1500; },
                        {&stop, nullptr, {}});
  ASSERT_TRUE(first.interrupted);
  const nlohmann::json state = nlohmann::json::parse(first.state.dump());
  const CmaEsResult rest = CmaEs(s).minimize(ellipsoid, 4, lo, hi, {}, {nullptr, &state, {}});
  EXPECT_EQ(rest.x, whole.x);
  EXPECT_EQ(rest.restart_best, whole.restart_best);
  EXPECT_EQ(rest.evaluations, whole.evaluations);
}

namespace {
/// A separable ellipsoid in 40 dimensions, axis weights 1 to 1e4, minimum at x_d = 0.01 d.
void separable_ellipsoid(const double* const* x, std::size_t count, Evaluation* out) {
  for (std::size_t k = 0; k < count; ++k) {
    double s = 0;
    for (int d = 0; d < 40; ++d)
      s += std::pow(1e4, d / 39.0) * (x[k][d] - 0.01 * d) * (x[k][d] - 0.01 * d);
    out[k] = {s, 0.0};
  }
}
}  // namespace

TEST(CmaEs, TheDiagonalVariantLearnsASeparableEllipsoidsScalesAndKeepsItsCovarianceDiagonal) {
  // sep-CMA-ES (Ros and Hansen 2008): a diagonal covariance learnt (D + 2) / 3 times faster
  // finds the minimum of a separable ill-conditioned ellipsoid in 40 dimensions well inside
  // a budget of 30000 evaluations; its state's covariance has no off-diagonal entry and its
  // rotation is the identity; stopped and resumed, it ends where the uninterrupted run ends.
  CmaEsSettings s;
  s.max_evaluations = 30000;
  s.population = 16;
  s.initial_step = 0.3;
  s.diagonal = true;
  s.seed = 5;
  const std::vector<double> lo(40, -1.0), hi(40, 1.0);
  const CmaEsResult whole = CmaEs(s).minimize(separable_ellipsoid, 8, lo, hi);
  for (int d = 0; d < 40; ++d) EXPECT_NEAR(whole.x[d], 0.01 * d, 1e-3) << d;
  EXPECT_EQ(CmaEsOptimizer(s).settings().value("cmaes_covariance", ""), "diagonal");
  EXPECT_FALSE(CmaEsOptimizer(CmaEsSettings{}).settings().contains("cmaes_covariance"));
  std::atomic<bool> stop{false};
  const CmaEsResult first =
      CmaEs(s).minimize(separable_ellipsoid, 8, lo, hi,
                        [&](long e, const Evaluation&) { stop = e >= 8000; }, {&stop, nullptr, {}});
  ASSERT_TRUE(first.interrupted);
  const std::vector<double> c = first.state.at("C").get<std::vector<double>>();
  const std::vector<double> b = first.state.at("B").get<std::vector<double>>();
  ASSERT_EQ(c.size(), 1600u);
  ASSERT_EQ(b.size(), 1600u);
  double diagonal_sum = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      if (i == j) {
        diagonal_sum += c[40 * j + i];
        EXPECT_EQ(b[40 * j + i], 1.0);
      } else {
        EXPECT_EQ(c[40 * j + i], 0.0) << i << ", " << j;
        EXPECT_EQ(b[40 * j + i], 0.0) << i << ", " << j;
      }
    }
  EXPECT_GT(diagonal_sum, 0.0);
  const nlohmann::json state = nlohmann::json::parse(first.state.dump());
  const CmaEsResult rest =
      CmaEs(s).minimize(separable_ellipsoid, 8, lo, hi, {}, {nullptr, &state, {}});
  EXPECT_EQ(rest.x, whole.x);
  EXPECT_EQ(rest.evaluations, whole.evaluations);
}
