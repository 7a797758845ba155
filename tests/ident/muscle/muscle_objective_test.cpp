// The fast objective against the straightforward reference (ReferenceMuscleObjective,
// which steps libmodels' MuscleTorqueModel): equal to a relative 1e-9 on random parameter sets
// inside the bounds, for both models, whatever lane or batch a candidate runs in; the projection
// of the forces against direct evaluations.
#include "axo/ident/muscle/muscle_objective.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "axo/models/hill_parameter_table.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::ident;

namespace {

const std::string kWearer = (test::source_dir() / "datasets/synthetic/wearer").string();

/// A random feasible point inside the bounds (rejection on the constraints).
std::vector<double> random_feasible(const ReferenceMuscleObjective& p, RandomStream& rng) {
  const auto lo = p.lower(), hi = p.upper();
  for (;;) {
    std::vector<double> x(lo.size());
    for (std::size_t d = 0; d < x.size(); ++d) x[d] = rng.uniform(lo[d], hi[d]);
    if (p(x).violation == 0) return x;
  }
}

class ObjectiveAgainstReference : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ObjectiveAgainstReference, EqualToRelativeOneInABillion) {
  const MuscleModelSetup setup = thesis_muscle_model(GetParam());
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const ReferenceMuscleObjective reference(data);
  const FastMuscleObjective fast(data);
  ASSERT_EQ(fast.dimension(), reference.dimension());
  RandomStream rng(derive_seed(7, GetParam()));
  std::vector<std::vector<double>> xs;
  for (int k = 0; k < 11; ++k) xs.push_back(random_feasible(reference, rng));
  // An infeasible one in the middle of a batch: refused the same way, neighbours unaffected.
  std::vector<double> bad = xs[0];
  bad[0] = 0.5;
  bad[1] = 0.4;       // both poles positive
  xs.push_back(bad);  // into place 3 (insert() trips GCC 12's -Warray-bounds here)
  std::rotate(xs.begin() + 3, xs.end() - 1, xs.end());
  std::vector<Evaluation> batched(xs.size());
  for (std::size_t start = 0; start < xs.size(); start += kObjectiveLanes) {
    const std::size_t count = std::min(kObjectiveLanes, xs.size() - start);
    std::vector<const double*> ptr;
    for (std::size_t k = 0; k < count; ++k) ptr.push_back(xs[start + k].data());
    fast.evaluate(ptr.data(), count, &batched[start]);
  }
  double worst = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const Evaluation want = reference(xs[k]);
    const Evaluation single = fast(xs[k]);
    if (want.violation > 0) {
      EXPECT_GT(batched[k].violation, 0.0);
      EXPECT_TRUE(std::isinf(batched[k].objective));
      continue;
    }
    ASSERT_TRUE(std::isfinite(want.objective));
    const double rel = std::abs(batched[k].objective - want.objective) / want.objective;
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 1e-9) << "candidate " << k;
    // The lane a candidate runs in does not change its objective at all.
    EXPECT_EQ(single.objective, batched[k].objective) << "candidate " << k;
  }
  std::printf("%s: worst relative difference %.2e over %zu candidates\n", GetParam().c_str(), worst,
              xs.size());
  // Per sample too, on a validation exercise.
  for (std::size_t e = 0; e < data.exercises.size(); ++e) {
    if (data.exercises[e].fit) continue;
    const auto want = reference.torque(xs[1], data.exercises[e]);
    const auto got = fast.torque(xs[1], e);
    ASSERT_EQ(want.size(), got.size());
    double scale = 0, diff = 0;
    for (std::size_t n = 0; n < want.size(); ++n) {
      scale = std::max(scale, std::abs(want[n]));
      diff = std::max(diff, std::abs(want[n] - got[n]));
    }
    EXPECT_LE(diff, 1e-9 * scale) << data.exercises[e].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ObjectiveAgainstReference,
                         ::testing::Values("2-muscle", "4-muscle"),
                         [](const auto& info) { return info.param.substr(0, 1) + "muscle"; });

TEST(FastMuscleObjective, RefusesBadArguments) {
  const CalibrationData data =
      load_calibration_data(kWearer + "/session.json", thesis_muscle_model("2-muscle"));
  const FastMuscleObjective fast(data);
  EXPECT_THROW(fast(std::vector<double>(25, 0.5)), std::invalid_argument);
  std::vector<double> x(26, 0.5);
  const double* p = x.data();
  Evaluation e;
  EXPECT_THROW(fast.evaluate(&p, 0, &e), std::invalid_argument);
  EXPECT_THROW(fast.evaluate(&p, 9, &e), std::invalid_argument);
}

TEST(FastMuscleObjective, PopulationOnThePoolIsBitIdenticalForAnyThreadCount) {
  // One task per (batch, fit exercise) on the persistent pool: the objective and the residuals of
  // every candidate must not change in the last bit with the thread count, and must equal
  // evaluate() and fit_residuals() batch by batch.
  const MuscleModelSetup setup = thesis_muscle_model("4-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const ReferenceMuscleObjective reference(data);
  const FastMuscleObjective fast(data);
  RandomStream rng(11);
  std::vector<std::vector<double>> xs;
  for (int k = 0; k < 19; ++k) xs.push_back(random_feasible(reference, rng));
  std::vector<double> bad = xs[2];
  bad[0] = 0.5;
  bad[1] = 0.4;
  xs.push_back(bad);  // into place 5 (insert() trips GCC 12's -Warray-bounds here)
  std::rotate(xs.begin() + 5, xs.end() - 1, xs.end());
  std::vector<const double*> ptr;
  for (const auto& x : xs) ptr.push_back(x.data());
  std::vector<Evaluation> by_batch(xs.size());
  for (std::size_t start = 0; start < xs.size(); start += kObjectiveLanes)
    fast.evaluate(&ptr[start], std::min(kObjectiveLanes, xs.size() - start), &by_batch[start]);
  for (int threads : {1, 2, 3, 7}) {
    std::vector<Evaluation> pooled(xs.size());
    fast.evaluate_population(ptr, pooled.data(), threads);
    for (std::size_t k = 0; k < xs.size(); ++k) {
      EXPECT_EQ(pooled[k].violation, by_batch[k].violation) << k << ", threads " << threads;
      if (k == 5) {
        EXPECT_TRUE(std::isinf(pooled[k].objective));
      } else {
        EXPECT_EQ(pooled[k].objective, by_batch[k].objective) << k << ", threads " << threads;
      }
    }
  }
  // Residuals: feasible candidates only (the polish's Jacobian points).
  xs.erase(xs.begin() + 5);
  ptr.erase(ptr.begin() + 5);
  const std::size_t N = fast.fit_samples();
  std::vector<std::vector<double>> want(xs.size(), std::vector<double>(N));
  for (std::size_t start = 0; start < xs.size(); start += kObjectiveLanes) {
    std::vector<double*> out;
    for (std::size_t k = start; k < std::min(xs.size(), start + kObjectiveLanes); ++k)
      out.push_back(want[k].data());
    fast.fit_residuals(&ptr[start], out.size(), out.data());
  }
  for (int threads : {1, 2, 5}) {
    std::vector<std::vector<double>> got(xs.size(), std::vector<double>(N, NAN));
    std::vector<double*> out;
    for (auto& g : got) out.push_back(g.data());
    fast.fit_residuals_population(ptr, out, threads);
    EXPECT_EQ(got, want) << "threads " << threads;
  }
  // The sum of the squared residuals is the objective (the two paths agree to rounding).
  double se = 0;
  for (double r : want[0]) se += r * r;
  EXPECT_NEAR(se / static_cast<double>(N), by_batch[0].objective, 1e-12 * by_batch[0].objective);
}

TEST(FastMuscleObjective, JacobianFromOneMusclesShareIsTheWholePointsDifference) {
  // The polish's forward differences from one-muscle kernel runs (fit_residuals_and_differences)
  // against the independent path, the problem's default that simulates every moved point whole:
  // the residuals at x to rounding (the shares' sum), each column to the rounding of the
  // whole-point difference; bit-identical for any thread count; bad columns and steps refused.
  for (const std::string model : {"2-muscle", "4-muscle"}) {
    const MuscleModelSetup setup = thesis_muscle_model(model);
    const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
    const ReferenceMuscleObjective reference(data);
    const FastMuscleObjective fast(data);
    const MuscleOptimizerAdaptor problem(fast, setup);
    RandomStream rng(model == "2-muscle" ? 21 : 22);
    const std::vector<double> x = random_feasible(reference, rng);
    // The polish's step rule, at a coarser fraction so that rounding is a smaller share.
    const auto [columns, steps] = difference_columns(problem, x, 1e-6);
    ASSERT_GT(columns.size(), x.size() / 2) << model;
    const std::size_t N = fast.fit_samples(), K = columns.size();
    const auto run = [&](bool whole, int threads, std::vector<double>& r,
                         std::vector<std::vector<double>>& J) {
      r.assign(N, NAN);
      J.assign(K, std::vector<double>(N, NAN));
      std::vector<double*> out;
      for (auto& c : J) out.push_back(c.data());
      if (whole)
        problem.LeastSquaresProblem::residuals_and_differences(x.data(), columns, steps, r.data(),
                                                               out, threads);
      else
        problem.residuals_and_differences(x.data(), columns, steps, r.data(), out, threads);
    };
    std::vector<double> r_whole, r_share;
    std::vector<std::vector<double>> J_whole, J_share;
    run(true, 2, r_whole, J_whole);
    run(false, 1, r_share, J_share);
    std::vector<double> r_direct(N);
    double* out = r_direct.data();
    const double* p = x.data();
    fast.fit_residuals(&p, 1, &out);
    EXPECT_EQ(r_whole, r_direct) << model;
    double r_max = 0;
    for (double v : r_direct) r_max = std::max(r_max, std::abs(v));
    for (std::size_t n = 0; n < N; ++n)  // the shares' sum: a few roundings of the torque
      ASSERT_NEAR(r_share[n], r_direct[n], 16 * 2.2e-16 * (r_max + 100.0)) << model << " " << n;
    std::size_t nonzero = 0;
    for (std::size_t k = 0; k < K; ++k) {
      double col_max = 0, diff_max = 0;
      for (std::size_t n = 0; n < N; ++n) {
        col_max = std::max(col_max, std::abs(J_whole[k][n]));
        diff_max = std::max(diff_max, std::abs(J_share[k][n] - J_whole[k][n]));
      }
      if (col_max > 0) ++nonzero;
      // The whole-point difference carries the rounding of torques of up to |r| + |y| (a few
      // ulps of the largest residual, over the step); the share's is smaller.
      const double rounding = 64 * 2.2e-16 * (r_max + 100.0) / std::abs(steps[k]);
      EXPECT_LE(diff_max, 1e-9 * col_max + rounding)
          << model << " column " << problem.parameter_names()[columns[k]];
    }
    EXPECT_GT(nonzero, K / 2) << model;  // the comparison is not between zeros
    for (int threads : {2, 3, 7}) {
      std::vector<double> r;
      std::vector<std::vector<double>> J;
      run(false, threads, r, J);
      EXPECT_EQ(r, r_share) << model << ", threads " << threads;
      EXPECT_EQ(J, J_share) << model << ", threads " << threads;
    }
  }
  const MuscleModelSetup setup = thesis_muscle_model("2-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const FastMuscleObjective fast(data);
  std::vector<double> r(fast.fit_samples()), c(fast.fit_samples());
  const std::vector<double> x(fast.dimension(), 0.5);
  EXPECT_THROW(fast.fit_residuals_and_differences(x.data(), {26}, {1e-6}, r.data(), {c.data()}, 1),
               std::invalid_argument);
  EXPECT_THROW(fast.fit_residuals_and_differences(x.data(), {3}, {0.0}, r.data(), {c.data()}, 1),
               std::invalid_argument);
  EXPECT_THROW(fast.fit_residuals_and_differences(x.data(), {3}, {}, r.data(), {c.data()}, 1),
               std::invalid_argument);
}

TEST(FastMuscleObjective, ProjectedForcesFitBestAndScoreAsTheirPoint) {
  // Variable projection of the forces: the projected objective of x is the direct objective of x
  // with the forces it chose, no choice of forces inside the bounds scores lower, and x's own
  // forces do not matter (the torque is linear in them).
  const MuscleModelSetup setup = thesis_muscle_model("4-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const ReferenceMuscleObjective reference(data);
  const FastMuscleObjective fast(data);
  const MuscleOptimizerAdaptor given(fast, setup), projected(fast, setup, ForceHandling::projected);
  const auto lo = given.lower(), hi = given.upper();
  std::vector<double> F_lo, F_hi;
  std::vector<std::size_t> at;
  for (std::size_t m = 0; m < 4; ++m) {
    at.push_back(models::hill_index(m, models::HillParameter::F_CEmax));
    F_lo.push_back(lo[at.back()]);
    F_hi.push_back(hi[at.back()]);
  }
  RandomStream rng(5);
  for (int k = 0; k < 6; ++k) {
    std::vector<double> x = random_feasible(reference, rng);
    Evaluation e;
    double F[4];
    fast.evaluate_projected_population({x.data()}, F_lo.data(), F_hi.data(), &e, F, 2);
    std::vector<double> chosen = x;
    for (std::size_t m = 0; m < 4; ++m) {
      chosen[at[m]] = F[m];
      EXPECT_GE(F[m], F_lo[m]);
      EXPECT_LE(F[m], F_hi[m]);
    }
    const double direct = fast(chosen).objective;
    EXPECT_NEAR(e.objective, direct, 1e-9 * direct) << k;
    // complete() writes the same forces; the projected problem scores x as the given one the
    // completed point.
    std::vector<double> completed = x;
    projected.complete(completed);
    EXPECT_EQ(completed, chosen);
    const double* px = x.data();
    Evaluation via_problem;
    projected.evaluate(&px, 1, &via_problem);
    EXPECT_EQ(via_problem.objective, e.objective);
    // No other forces do better.
    for (int t = 0; t < 20; ++t) {
      std::vector<double> other = chosen;
      for (std::size_t m = 0; m < 4; ++m)
        other[at[m]] = std::clamp(F[m] * std::exp(0.3 * rng.normal()), F_lo[m], F_hi[m]);
      EXPECT_GE(fast(other).objective, e.objective * (1 - 1e-9)) << k << ", " << t;
    }
    // Starting from other forces: the same choice.
    std::vector<double> moved = x;
    for (std::size_t m = 0; m < 4; ++m) moved[at[m]] = rng.uniform(F_lo[m], F_hi[m]);
    Evaluation e2;
    double F2[4];
    fast.evaluate_projected_population({moved.data()}, F_lo.data(), F_hi.data(), &e2, F2, 1);
    EXPECT_NEAR(e2.objective, e.objective, 1e-9 * e.objective) << k;
    for (std::size_t m = 0; m < 4; ++m) EXPECT_NEAR(F2[m], F[m], 1e-6 * F[m]) << k;
  }
  // A population on any number of threads: the same values to the last bit.
  std::vector<std::vector<double>> pop;
  for (int k = 0; k < 11; ++k) pop.push_back(random_feasible(reference, rng));
  std::vector<const double*> ptr;
  for (const auto& x : pop) ptr.push_back(x.data());
  std::vector<Evaluation> one(pop.size()), many(pop.size());
  std::vector<double> F1(pop.size() * 4), Fn(pop.size() * 4);
  fast.evaluate_projected_population(ptr, F_lo.data(), F_hi.data(), one.data(), F1.data(), 1);
  fast.evaluate_projected_population(ptr, F_lo.data(), F_hi.data(), many.data(), Fn.data(), 3);
  for (std::size_t k = 0; k < pop.size(); ++k) EXPECT_EQ(one[k].objective, many[k].objective);
  EXPECT_EQ(F1, Fn);
  // An infeasible point: infinite objective, its forces left as they were.
  std::vector<double> bad = random_feasible(reference, rng);
  bad[0] = 0.5;
  bad[1] = 0.4;
  Evaluation e;
  double F[4];
  fast.evaluate_projected_population({bad.data()}, F_lo.data(), F_hi.data(), &e, F, 1);
  EXPECT_GT(e.violation, 0);
  EXPECT_TRUE(std::isinf(e.objective));
  EXPECT_EQ(F[2], bad[at[2]]);
}

TEST(FastMuscleObjective, RecombinationIsTheBestOfEveryChoiceScoredWhole) {
  // Muscle by muscle recombination: every choice of one point per muscle, built as a
  // whole point and scored by the whole-point kernel with the forces projected, against the one
  // Gram matrix of the shares that best_muscle_combination scores them from.
  const MuscleModelSetup setup = thesis_muscle_model("4-muscle");
  const CalibrationData data = load_calibration_data(kWearer + "/session.json", setup);
  const ReferenceMuscleObjective reference(data);
  const FastMuscleObjective fast(data);
  const MuscleOptimizerAdaptor given(fast, setup);
  const auto lo = given.lower(), hi = given.upper();
  std::vector<double> F_lo, F_hi;
  for (std::size_t m = 0; m < 4; ++m) {
    F_lo.push_back(lo[models::hill_index(m, models::HillParameter::F_CEmax)]);
    F_hi.push_back(hi[models::hill_index(m, models::HillParameter::F_CEmax)]);
  }
  RandomStream rng(11);
  std::vector<std::vector<double>> points;
  for (int k = 0; k < 3; ++k) points.push_back(random_feasible(reference, rng));
  std::vector<const double*> ptr;
  for (const auto& p : points) ptr.push_back(p.data());
  const std::size_t B = models::kHillParameterCount;
  double best = INFINITY;
  std::vector<std::size_t> argmin;
  std::vector<double> best_forces(4);
  for (std::size_t choice = 0; choice < 81; ++choice) {
    std::vector<std::size_t> from{choice / 27, choice / 9 % 3, choice / 3 % 3, choice % 3};
    std::vector<double> x(4 * B);
    for (std::size_t m = 0; m < 4; ++m)
      std::copy(points[from[m]].begin() + static_cast<std::ptrdiff_t>(m * B),
                points[from[m]].begin() + static_cast<std::ptrdiff_t>((m + 1) * B),
                x.begin() + static_cast<std::ptrdiff_t>(m * B));
    Evaluation e;
    double F[4];
    fast.evaluate_projected_population({x.data()}, F_lo.data(), F_hi.data(), &e, F, 1);
    if (e.objective < best) {
      best = e.objective;
      argmin = from;
      best_forces.assign(F, F + 4);
    }
  }
  const auto c = fast.best_muscle_combination(ptr, F_lo.data(), F_hi.data(), 1);
  EXPECT_NEAR(c.mse, best, 1e-9 * best);
  EXPECT_EQ(c.from, argmin);
  for (std::size_t m = 0; m < 4; ++m) EXPECT_NEAR(c.forces[m], best_forces[m], 1e-6 * F_hi[m]);
  // No point alone does as well as the best mix of these random points (they are far apart).
  EXPECT_FALSE(argmin[0] == argmin[1] && argmin[1] == argmin[2] && argmin[2] == argmin[3]);
  // The same to the last bit on any number of threads.
  const auto c3 = fast.best_muscle_combination(ptr, F_lo.data(), F_hi.data(), 3);
  EXPECT_EQ(c3.mse, c.mse);
  EXPECT_EQ(c3.from, c.from);
  EXPECT_EQ(c3.forces, c.forces);
  // Through the problem: the combined point itself, with those forces, scores the MSE.
  std::vector<double> x;
  Evaluation e;
  ASSERT_TRUE(given.recombine_blocks(points, 2, x, e));
  EXPECT_NEAR(e.objective, c.mse, 1e-9 * c.mse);
  EXPECT_NEAR(fast(x).objective, c.mse, 1e-9 * c.mse);
  for (std::size_t m = 0; m < 4; ++m) {
    EXPECT_EQ(x[m * B + 3], points[c.from[m]][m * B + 3]);  // a block's other parameters as given
    EXPECT_EQ(x[models::hill_index(m, models::HillParameter::F_CEmax)], c.forces[m]);
  }
  // Refused or declined: an infeasible point is left out, and one feasible point is no mix.
  std::vector<double> bad = points[0];
  bad[0] = 0.5;
  bad[1] = 0.4;  // both poles positive
  const std::vector<std::vector<double>> one_feasible{points[1], bad},
      short_point{points[0], std::vector<double>(5, 0.0)};
  EXPECT_FALSE(given.recombine_blocks(one_feasible, 1, x, e));
  const std::vector<const double*> infeasible{bad.data()}, none;
  EXPECT_THROW(fast.best_muscle_combination(infeasible, F_lo.data(), F_hi.data(), 1),
               std::invalid_argument);
  EXPECT_THROW(fast.best_muscle_combination(none, F_lo.data(), F_hi.data(), 1),
               std::invalid_argument);
  EXPECT_THROW(given.recombine_blocks(short_point, 1, x, e), std::invalid_argument);
}
