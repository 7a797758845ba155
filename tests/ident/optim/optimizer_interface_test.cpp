// The optimizer interface on its own (optim/problem.hpp, optim/optimizer.hpp, optim/methods.hpp):
// every algorithm minimizes a problem with a known minimum through the one interface, is
// deterministic for a seed, returns interrupted when stopped, and the method table is consistent.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>

#include "axo/ident/optim/cma_es.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "axo/ident/optim/methods.hpp"
#include "axo/ident/optim/nlopt_cobyla.hpp"
#include "axo/ident/optim/particle_swarm.hpp"

using namespace axo::ident;

namespace {

/// Residuals r_i = x_i - c_i on [-1, 2]^3 with the constraint x_0 + x_1 <= 1.5: the minimum of
/// the mean square is at c = (0.5, 0.25, -0.3) (feasible, inside the box), objective 0.
class Shifted final : public LeastSquaresProblem {
 public:
  std::size_t dimension() const override { return 3; }
  std::vector<double> lower() const override { return {-1, -1, -1}; }
  std::vector<double> upper() const override { return {2, 2, 2}; }
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const override {
    for (std::size_t k = 0; k < count; ++k) {
      double se = 0;
      for (std::size_t i = 0; i < 3; ++i) se += (x[k][i] - c[i]) * (x[k][i] - c[i]);
      out[k] = {se / 3, violation(x[k])};
    }
  }
  double violation(const double* x) const override { return std::max(0.0, x[0] + x[1] - 1.5); }
  std::size_t batch_size() const override { return 4; }
  std::size_t residual_count() const override { return 3; }
  void residuals(const double* const* x, std::size_t count, double* const* out) const override {
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t i = 0; i < 3; ++i) out[k][i] = x[k][i] - c[i];
  }
  std::vector<std::string> parameter_names() const override { return {"a", "b", "c"}; }
  static constexpr double c[3] = {0.5, 0.25, -0.3};
};

OptimizerResult run(const Optimizer& a, const Problem& p, std::uint64_t seed,
                    const std::vector<double>* start = nullptr,
                    const std::atomic<bool>* stop = nullptr) {
  OptimizerRun r;
  r.seed = seed;
  r.threads = 2;
  r.start = start;
  r.stop = stop;
  return a.minimize(p, r);
}

}  // namespace

TEST(OptimizerInterface, EveryAlgorithmFindsTheKnownMinimumAndRepeatsForASeed) {
  const Shifted p;
  PsoSettings pso;
  pso.generations = 300;
  CmaEsSettings cma;
  cma.max_evaluations = 3000;
  const PsoOptimizer a(pso);
  const CmaEsOptimizer b(cma);
  const NloptCobyla c(2000);
  for (const Optimizer* o : std::initializer_list<const Optimizer*>{&a, &b, &c}) {
    const OptimizerResult r = run(*o, p, 7);
    ASSERT_FALSE(r.interrupted) << o->name();
    EXPECT_EQ(r.best.violation, 0.0) << o->name();
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], Shifted::c[i], 1e-3) << o->name();
    EXPECT_GT(r.evaluations, 0) << o->name();
    EXPECT_EQ(r.convergence.size(), r.convergence_evaluations.size()) << o->name();
    const OptimizerResult again = run(*o, p, 7);
    EXPECT_EQ(again.x, r.x) << o->name() << ": not deterministic for a seed";
  }
}

TEST(OptimizerInterface, ThePolishStartsFromThePointItIsGivenAndNeedsResiduals) {
  const Shifted p;
  const LevenbergMarquardt lm(20);
  const std::vector<double> start{1.0, 0.1, 0.4};
  const OptimizerResult r = run(lm, p, 1, &start);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], Shifted::c[i], 1e-8);
  EXPECT_THROW(run(lm, p, 1), std::invalid_argument);  // no start point
  EXPECT_THROW(LevenbergMarquardt(0), std::invalid_argument);
  EXPECT_THROW(NloptCobyla(0), std::invalid_argument);
  PsoSettings bad;
  bad.particles = 1;
  EXPECT_THROW(PsoOptimizer{bad}, std::invalid_argument);
}

TEST(OptimizerInterface, AStoppedRunSaysSoAndCmaEsResumesToTheUninterruptedResult) {
  const Shifted p;
  CmaEsSettings cma;
  cma.max_evaluations = 2000;
  const CmaEsOptimizer a(cma);
  const std::atomic<bool> stop{true};
  const OptimizerResult stopped = run(a, p, 3, nullptr, &stop);
  EXPECT_TRUE(stopped.interrupted);
  ASSERT_TRUE(stopped.state.is_object());
  EXPECT_NE(a.describe_state(stopped.state).find("CMA-ES evaluation"), std::string::npos);
  OptimizerRun r;
  r.seed = 3;
  r.threads = 2;
  r.resume = &stopped.state;
  const OptimizerResult resumed = a.minimize(p, r);
  EXPECT_EQ(resumed.x, run(a, p, 3).x);
  EXPECT_TRUE(run(PsoOptimizer(PsoSettings{}), p, 3, nullptr, &stop).interrupted);
}

TEST(OptimizationMethods, TheTableNamesEachMethodOnceAndItsAlgorithmsSettingsDoNotCollide) {
  std::set<std::string> names;
  for (const OptimizationMethod& m : optimization_methods()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_GE(m.default_starts, 1);
    const OptimizerSequence algorithms = m.build(OptimizerSettings{});
    ASSERT_FALSE(algorithms.empty()) << m.name;
    std::set<std::string> keys;
    for (const auto& a : algorithms) {
      const nlohmann::json settings = a->settings();
      for (const auto& [k, v] : settings.items())
        EXPECT_TRUE(keys.insert(k).second) << m.name << ": setting " << k << " twice";
    }
  }
  EXPECT_EQ(std::string(optimization_methods().front().name), "cmaes-lm");
  EXPECT_EQ(optimization_method_names(), "cmaes-lm, pso-lm, pso or nlopt");
  try {
    optimization_method("bfgs");
    ADD_FAILURE() << "an unknown method was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "optimizer 'bfgs': expected cmaes-lm, pso-lm, pso or nlopt");
  }
}

namespace {

/// Two residuals, sin(3 x) and 0.3 (x - 3), on [-2.5, 4]: the mean square has a local minimum
/// near every multiple of pi / 3; the global one near 3.1 (about 0.0004), one near -2.1 at about
/// 1.2 (0.09 (x - 3)^2 / 2 there).
class ManyBasins final : public LeastSquaresProblem {
 public:
  /// With another centre c (0.3 (x - c) the second residual) the global minimum moves next to c.
  explicit ManyBasins(double centre = 3) : c_(centre) {}
  std::size_t dimension() const override { return 1; }
  std::vector<double> lower() const override { return {-2.5}; }
  std::vector<double> upper() const override { return {4}; }
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const override {
    for (std::size_t k = 0; k < count; ++k) {
      const double a = std::sin(3 * x[k][0]), b = 0.3 * (x[k][0] - c_);
      out[k] = {(a * a + b * b) / 2, 0.0};
    }
  }
  std::size_t residual_count() const override { return 2; }
  void residuals(const double* const* x, std::size_t count, double* const* out) const override {
    points += static_cast<long>(count);
    for (std::size_t k = 0; k < count; ++k) {
      out[k][0] = std::sin(3 * x[k][0]);
      out[k][1] = 0.3 * (x[k][0] - c_);
    }
  }
  std::vector<std::string> parameter_names() const override { return {"x"}; }
  mutable std::atomic<long> points{0};  ///< residual vectors computed, counted here

 private:
  double c_;
};

}  // namespace

TEST(OptimizerInterface, ThePolishsConvergenceCountsTheEvaluationsTheProblemSaw) {
  // The evaluations at each polish iteration are counted, not estimated: after the screening's,
  // rising, never more than the problem computed, and the result's total is exactly that.
  const ManyBasins p;
  const std::vector<double> start{-2.0};
  const std::vector<std::vector<double>> candidates{{-2.0}, {3.3}};
  OptimizerRun r;
  r.start = &start;
  r.candidates = &candidates;
  const OptimizerResult screened = LevenbergMarquardt(50, 5).minimize(p, r);
  ASSERT_FALSE(screened.convergence_evaluations.empty());
  EXPECT_EQ(screened.convergence.size(), screened.convergence_evaluations.size());
  // (Ceres may try a step after its last iteration's callback: the last entry is at most the
  // whole count.)
  EXPECT_LE(static_cast<long>(screened.convergence_evaluations.back()), p.points.load());
  EXPECT_EQ(screened.evaluations, p.points.load());
  for (std::size_t k = 1; k < screened.convergence_evaluations.size(); ++k)
    EXPECT_GE(screened.convergence_evaluations[k], screened.convergence_evaluations[k - 1]);
  // The first entry (Ceres's iteration 0: the start's residuals and one Jacobian, 2 points in
  // one dimension) comes right after the screening, which costs what its two 5-iteration polishes
  // cost on their own.
  const long before = p.points.load();
  PolishSettings five;
  five.max_iterations = 5;
  for (const auto& c : candidates) polish_least_squares(p, c, five);
  const long screening = p.points.load() - before;
  EXPECT_GT(screened.convergence_evaluations.front(), static_cast<double>(screening));
  EXPECT_LE(screened.convergence_evaluations.front(), static_cast<double>(screening + 3));
}

TEST(OptimizerInterface, ThePolishScreensTheCandidatesAndGoesOnFromTheBest) {
  // From -2.0 the polish alone ends in the local minimum near -2.1; given 3.3 as a candidate
  // too, the screening (5 iterations each) finds the better basin and the polish ends near 3.1.
  const ManyBasins p;
  const std::vector<double> start{-2.0};
  const std::vector<std::vector<double>> candidates{{-2.0}, {3.3}};
  OptimizerRun r;
  r.start = &start;
  const OptimizerResult plain = LevenbergMarquardt(50).minimize(p, r);
  EXPECT_GT(plain.best.objective, 0.5);
  EXPECT_LT(plain.x[0], -1.5);
  r.candidates = &candidates;
  const OptimizerResult screened = LevenbergMarquardt(50, 5).minimize(p, r);
  EXPECT_LT(screened.best.objective, 0.01);
  EXPECT_NEAR(screened.x[0], 3.1, 0.1);
  EXPECT_GT(screened.evaluations, plain.evaluations);  // the screening's iterations count
  // Screened on a cheaper problem whose best basin is the other one (centre -2.1), the
  // candidates are still judged on the problem itself: the polish goes on from near 3.1.
  const ManyBasins misleading(-2.1);
  r.screen = &misleading;
  const OptimizerResult judged = LevenbergMarquardt(50, 5).minimize(p, r);
  EXPECT_LT(judged.best.objective, 0.01);
  EXPECT_NEAR(judged.x[0], 3.1, 0.1);
  r.screen = nullptr;
  // Without screening iterations the candidates are not tried.
  const OptimizerResult off = LevenbergMarquardt(50, 0).minimize(p, r);
  EXPECT_EQ(off.x, plain.x);
  EXPECT_THROW(LevenbergMarquardt(50, -1), std::invalid_argument);
}

namespace {

/// Two independent ManyBasins, one per coordinate (each coordinate a block of its own): the
/// residuals are a sum of parts, each moved by its own block, as recombine_blocks wants.
class TwoBlockBasins final : public LeastSquaresProblem {
 public:
  std::size_t dimension() const override { return 2; }
  std::vector<double> lower() const override { return {-2.5, -2.5}; }
  std::vector<double> upper() const override { return {4, 4}; }
  static double block_sse(double x) {
    const double a = std::sin(3 * x), b = 0.3 * (x - 3);
    return a * a + b * b;
  }
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const override {
    for (std::size_t k = 0; k < count; ++k)
      out[k] = {(block_sse(x[k][0]) + block_sse(x[k][1])) / 4, 0.0};
  }
  std::size_t residual_count() const override { return 4; }
  void residuals(const double* const* x, std::size_t count, double* const* out) const override {
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t j = 0; j < 2; ++j) {
        out[k][2 * j] = std::sin(3 * x[k][j]);
        out[k][2 * j + 1] = 0.3 * (x[k][j] - 3);
      }
  }
  /// Each block from the point whose block fits best (exact: the blocks do not interact).
  bool recombine_blocks(const std::vector<std::vector<double>>& points, int, std::vector<double>& x,
                        Evaluation& e) const override {
    ++recombined;
    if (points.size() < 2) return false;
    x = points[0];
    for (const auto& p : points)
      for (std::size_t j = 0; j < 2; ++j)
        if (block_sse(p[j]) < block_sse(x[j])) x[j] = p[j];
    const double* px = x.data();
    evaluate(&px, 1, &e);
    return true;
  }
  std::vector<std::string> parameter_names() const override { return {"a", "b"}; }
  mutable int recombined{0};
};

}  // namespace

TEST(OptimizerInterface, ThePolishCanGoOnFromTheBestRecombinationOfTheScreenedCandidates) {
  // Each candidate has one coordinate in the better basin (near 3.1) and one in a worse one (near
  // -2.1): screened, neither reaches the minimum, and the polish from either stays in its basins.
  // Recombined block by block, the screened candidates give a start in both better basins.
  const TwoBlockBasins p;
  const std::vector<double> start{3.3, -2.0};
  const std::vector<std::vector<double>> candidates{{3.3, -2.0}, {-2.0, 3.3}};
  OptimizerRun r;
  r.start = &start;
  r.candidates = &candidates;
  const OptimizerResult screened = LevenbergMarquardt(50, 5).minimize(p, r);
  EXPECT_GT(screened.best.objective, 0.1);
  EXPECT_EQ(p.recombined, 0);
  const LevenbergMarquardt recombining(50, 5, true);
  EXPECT_EQ(recombining.settings().value("polish_recombination", ""), "blocks");
  EXPECT_FALSE(LevenbergMarquardt(50, 5).settings().contains("polish_recombination"));
  const OptimizerResult mixed = recombining.minimize(p, r);
  EXPECT_EQ(p.recombined, 1);
  EXPECT_LT(mixed.best.objective, 0.01);
  EXPECT_NEAR(mixed.x[0], 3.1, 0.1);
  EXPECT_NEAR(mixed.x[1], 3.1, 0.1);
  EXPECT_GT(mixed.evaluations, 0);
  // A problem without blocks (the default recombine_blocks): the screening's result as before.
  const ManyBasins one;
  const std::vector<double> s1{-2.0};
  const std::vector<std::vector<double>> c1{{-2.0}, {3.3}};
  r.start = &s1;
  r.candidates = &c1;
  EXPECT_EQ(recombining.minimize(one, r).x, LevenbergMarquardt(50, 5).minimize(one, r).x);
  // The progress's total: two polishes' iterations (budget()), one polish's when no
  // recombination is polished (on_budget), and nothing said when both run.
  EXPECT_EQ(recombining.budget(), 100.0);
  std::vector<double> budgets;
  r.on_budget = [&](double b) { budgets.push_back(b); };
  recombining.minimize(one, r);
  EXPECT_EQ(budgets, std::vector<double>{50.0});
  r.start = &start;
  r.candidates = &candidates;
  budgets.clear();
  recombining.minimize(p, r);
  EXPECT_TRUE(budgets.empty());
}

namespace {

/// Box [-1, 2]^4; x_0 + x_1 <= 1.5, and x_3 >= 2 - 1e-7 (pinned next to its upper bound); x_2 held.
class StepRule final : public LeastSquaresProblem {
 public:
  std::size_t dimension() const override { return 4; }
  std::vector<double> lower() const override { return {-1, -1, -1, -1}; }
  std::vector<double> upper() const override { return {2, 2, 2, 2}; }
  void evaluate(const double* const* x, std::size_t count, Evaluation* out) const override {
    for (std::size_t k = 0; k < count; ++k) out[k] = {0.0, violation(x[k])};
  }
  double violation(const double* x) const override {
    return std::max(0.0, x[0] + x[1] - 1.5) + std::max(0.0, 2 - 1e-7 - x[3]);
  }
  std::size_t residual_count() const override { return 1; }
  void residuals(const double* const* x, std::size_t count, double* const* out) const override {
    for (std::size_t k = 0; k < count; ++k) out[k][0] = x[k][0];
  }
  std::vector<std::string> parameter_names() const override { return {"a", "b", "c", "d"}; }
  bool held(std::size_t j) const override { return j == 2; }
};

}  // namespace

TEST(OptimizerInterface, ForwardDifferenceStepsStepInwardAtABoundOrAConstraintAndSkipTheHeld) {
  // The rule stated in least_squares_polish.hpp, worked by hand on the box [-1, 2] (range 3):
  // fraction x range forward; backward at the upper bound or where forward breaks a constraint;
  // none for a held parameter or where neither direction is feasible (x_3 is pinned within 1e-7
  // of its bound, and a backward step of 3e-7 leaves the pin).
  const StepRule p;
  const double h = 1e-7 * 3.0;
  EXPECT_EQ(one_sided_difference_steps(p, {0.5, 0.25, 0, 2}), (std::vector<double>{h, h, 0, 0}));
  EXPECT_EQ(one_sided_difference_steps(p, {1.0, 0.5, 0, 2}), (std::vector<double>{-h, -h, 0, 0}));
  EXPECT_EQ(one_sided_difference_steps(p, {2, -1, 0, 2}), (std::vector<double>{-h, h, 0, 0}));
  const std::vector<double> coarse = one_sided_difference_steps(p, {0.5, 0.25, 0, 2}, 1e-3);
  EXPECT_DOUBLE_EQ(coarse[0], 3e-3);
  EXPECT_DOUBLE_EQ(coarse[1], 3e-3);
  EXPECT_EQ(coarse[2], 0.0);
  EXPECT_EQ(coarse[3], 0.0);
  EXPECT_EQ(kPolishStepFraction, 1e-7);  // the polish's own, stated in its header
  EXPECT_THROW(one_sided_difference_steps(p, {0.5, 0.25, 0}), std::invalid_argument);
  for (double bad : {0.0, 1.0, -1e-7, double(NAN)})
    EXPECT_THROW(one_sided_difference_steps(p, {0.5, 0.25, 0, 2}, bad), std::invalid_argument);
  // The moved parameters alone, in order, with their steps (x_2 held, x_3 pinned: no column).
  const DifferenceColumns c = difference_columns(p, {2, -1, 0, 2});
  EXPECT_EQ(c.columns, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(c.steps, (std::vector<double>{-h, h}));
  EXPECT_EQ(difference_columns(p, {0.5, 0.25, 0, 2}, 1e-3).steps,
            (std::vector<double>{coarse[0], coarse[1]}));
}
