#include "axo/ident/muscle/muscle_objective.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

#include "axo/ident/optim/box_least_squares.hpp"
#include "axo/ident/run/worker_pool.hpp"
#include "axo/models/emg_chain.hpp"
#include "axo/models/muscle_geometry.hpp"
#include "muscle/muscle_objective_kernel.hpp"

namespace axo::ident {

FastMuscleObjective::FastMuscleObjective(const FastMuscleObjective&) = default;
FastMuscleObjective::FastMuscleObjective(FastMuscleObjective&&) noexcept = default;
FastMuscleObjective& FastMuscleObjective::operator=(const FastMuscleObjective&) = default;
FastMuscleObjective& FastMuscleObjective::operator=(FastMuscleObjective&&) noexcept = default;
FastMuscleObjective::~FastMuscleObjective() = default;

std::size_t FastMuscleObjective::fit_grid_samples() const {
  std::size_t grid = 0;
  for (const KernelExercise& e : exercises_)
    if (e.fit) grid += e.samples;
  return grid;
}

std::vector<std::size_t> FastMuscleObjective::fit_record_sizes() const {
  std::vector<std::size_t> sizes;
  for (const KernelExercise& e : exercises_)
    if (e.fit) sizes.push_back(e.torque_Nm.size());
  return sizes;
}

FastMuscleObjective::FastMuscleObjective(const CalibrationData& data, double Ts)
    : muscles_(data.setup.muscles.size()), Ts_(Ts) {
  if (muscles_ == 0 || muscles_ > models::kMaxMuscles)
    throw std::invalid_argument("FastMuscleObjective: need 1 to 4 muscles");
  for (const CalibrationExercise& ce : data.exercises) {
    KernelExercise e;
    e.samples = ce.psi.size();
    e.window_start = ce.window_start;
    e.fit = ce.fit;
    e.torque_Nm = ce.torque_Nm;
    if (e.samples - e.window_start != e.torque_Nm.size())
      throw std::invalid_argument("FastMuscleObjective: exercise '" + ce.name +
                                  "': window and measured torque differ in length");
    for (std::size_t m = 0; m < muscles_; ++m) {
      const models::Muscle id = data.setup.muscles[m];
      e.psi_padded[m].assign(models::kMaxDelaySamples, 0.0);
      for (const auto& psi : ce.psi) e.psi_padded[m].push_back(psi[m]);
      for (double th : ce.elbow_deg) {
        e.dl_mm[m].push_back(models::length_change_mm(id, th, 0.0, data.setup.geometry));
        e.arm_m[m].push_back(models::moment_arm_mm(id, th) / 1000.0);
      }
    }
    if (e.fit) {
      fit_exercises_.push_back(exercises_.size());
      fit_offsets_.push_back(fit_samples_);
      fit_samples_ += e.torque_Nm.size();
    }
    exercises_.push_back(std::move(e));
  }
  if (fit_samples_ == 0) throw std::invalid_argument("FastMuscleObjective: no fit exercise");
  by_length_.resize(fit_exercises_.size());
  std::iota(by_length_.begin(), by_length_.end(), std::size_t{0});
  std::stable_sort(by_length_.begin(), by_length_.end(), [&](std::size_t a, std::size_t b) {
    return exercises_[fit_exercises_[a]].samples > exercises_[fit_exercises_[b]].samples;
  });
}

double FastMuscleObjective::violation(const double* x) const {
  double v = 0;
  for (std::size_t m = 0; m < muscles_; ++m)
    v += muscle_constraint_violation(x + models::hill_index(m, models::HillParameter::C1));
  if (v > 0) return v;
  // Where the model is undefined (HillMuscle and ExcitationFilter refuse), count it infeasible.
  using models::HillParameter;
  for (std::size_t m = 0; m < muscles_; ++m) {
    const double* p = x + models::hill_index(m, HillParameter::C1);
    for (std::size_t k = 0; k < models::kHillParameterCount; ++k)
      if (!std::isfinite(p[k])) return 1.0;
    const auto at = [p](HillParameter k) { return models::hill_value(p, k); };
    const bool ok = at(HillParameter::L_CE0) > 0 && at(HillParameter::L_ts) > 0 &&
                    at(HillParameter::F_CEmax) > 0 && at(HillParameter::phi_v) > 0 &&
                    at(HillParameter::S_PE) > 0 && at(HillParameter::S_SE) > 0 &&
                    at(HillParameter::d) >= 0 &&
                    std::round(at(HillParameter::d) / Ts_) <= models::kMaxDelaySamples;
    if (!ok) return 1.0;
  }
  return 0.0;
}

namespace {

struct SquaredError final : LaneTorqueSink {
  const std::vector<double>* measured{};
  double se[kObjectiveLanes]{};
  void operator()(std::size_t n, const double* tau) override {
    const double y = (*measured)[n];
    for (std::size_t l = 0; l < kObjectiveLanes; ++l) se[l] += (tau[l] - y) * (tau[l] - y);
  }
};

struct Residuals final : LaneTorqueSink {
  const std::vector<double>* measured{};
  double* const* out{};
  std::size_t count{}, offset{};
  void operator()(std::size_t n, const double* tau) override {
    const double y = (*measured)[n];
    for (std::size_t l = 0; l < count; ++l) out[l][offset + n] = tau[l] - y;
  }
};

/// The normal equations of the forces' least squares, per lane: G = sum t t', b = sum t y over
/// the window (t each muscle's torque share), and sum y^2.
struct ForceGram final : LaneTorqueSink {
  static constexpr std::size_t M = models::kMaxMuscles;
  const std::vector<double>* measured{};
  std::size_t muscles{};
  double G[kObjectiveLanes][M * M]{}, b[kObjectiveLanes][M]{}, yy{};
  bool per_muscle() const override { return true; }
  void operator()(std::size_t n, const double* tau) override {
    const double y = (*measured)[n];
    yy += y * y;
    for (std::size_t l = 0; l < kObjectiveLanes; ++l)
      for (std::size_t i = 0; i < muscles; ++i) {
        const double ti = tau[i * kObjectiveLanes + l];
        b[l][i] += ti * y;
        for (std::size_t j = i; j < muscles; ++j)
          G[l][i * muscles + j] += ti * tau[j * kObjectiveLanes + l];
      }
  }
};

/// One muscle's torque share per lane (run_kernel_exercise_muscle), out[lane][n].
struct Shares final : LaneTorqueSink {
  double* const* out{};
  std::size_t count{};
  void operator()(std::size_t n, const double* tau) override {
    for (std::size_t l = 0; l < count; ++l) out[l][n] = tau[l];
  }
};

/// Every muscle's torque share per lane, out[lane * muscles + m][n].
struct AllShares final : LaneTorqueSink {
  double* const* out{};
  std::size_t count{}, muscles{};
  bool per_muscle() const override { return true; }
  void operator()(std::size_t n, const double* tau) override {
    for (std::size_t l = 0; l < count; ++l)
      for (std::size_t m = 0; m < muscles; ++m)
        out[l * muscles + m][n] = tau[m * kObjectiveLanes + l];
  }
};

struct Torque final : LaneTorqueSink {
  double* out{};
  void operator()(std::size_t n, const double* tau) override { out[n] = tau[0]; }
};

/// The forces' box least squares from the normal equations of shares computed at forces F (the
/// unknowns are the factors F* / F): the squared-error sum at the best forces inside
/// [force_lower, force_upper], written to forces.
double project_forces(std::size_t M, const double* G, const double* b, double yy, const double* F,
                      const double* force_lower, const double* force_upper, double* forces) {
  double lo[ForceGram::M]{}, hi[ForceGram::M]{};
  for (std::size_t m = 0; m < M; ++m) {
    lo[m] = force_lower[m] / F[m];
    hi[m] = force_upper[m] / F[m];
  }
  const BoxLeastSquaresResult r = box_least_squares(M, G, b, yy, lo, hi);
  for (std::size_t m = 0; m < M; ++m)
    forces[m] = std::clamp(r.s[m] * F[m], force_lower[m], force_upper[m]);
  return r.q;
}

}  // namespace

void FastMuscleObjective::squared_errors(std::size_t e, const double* const* x, std::size_t count,
                                         double* se) const {
  SquaredError sink;
  sink.measured = &exercises_[e].torque_Nm;
  run_kernel_exercise(exercises_[e], muscles_, x, count, Ts_, sink);
  std::copy(sink.se, sink.se + count, se);
}

void FastMuscleObjective::screen_feasible(const std::vector<const double*>& x, Evaluation* out,
                                          std::vector<const double*>& lanes,
                                          std::vector<std::size_t>& of) const {
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double v = violation(x[k]);
    out[k] = v > 0 ? Evaluation{INFINITY, v} : Evaluation{0.0, 0.0};
    if (v <= 0) {
      lanes.push_back(x[k]);
      of.push_back(k);
    }
  }
}

void FastMuscleObjective::for_each_batch_and_exercise(
    std::size_t candidates, int threads,
    const std::function<void(std::size_t fit_exercise, std::size_t batch)>& task) const {
  const std::size_t batches = (candidates + kObjectiveLanes - 1) / kObjectiveLanes;
  // Task t: the (t / batches)-th longest fit exercise on batch t mod batches.
  parallel_tasks(batches * fit_exercises_.size(), threads,
                 [&](std::size_t t) { task(by_length_[t / batches], t % batches); });
}

void FastMuscleObjective::evaluate(const double* const* x, std::size_t count,
                                   Evaluation* out) const {
  if (count == 0 || count > kObjectiveLanes)
    throw std::invalid_argument("FastMuscleObjective::evaluate: count must be 1..8");
  evaluate_population(std::vector<const double*>(x, x + count), out, 1);
}

void FastMuscleObjective::evaluate_population(const std::vector<const double*>& x, Evaluation* out,
                                              int threads) const {
  std::vector<const double*> lanes;
  std::vector<std::size_t> of;
  screen_feasible(x, out, lanes, of);
  if (lanes.empty()) return;
  const std::size_t batches = (lanes.size() + kObjectiveLanes - 1) / kObjectiveLanes;
  const std::size_t E = fit_exercises_.size();
  std::vector<std::array<double, kObjectiveLanes>> se(batches * E);
  for_each_batch_and_exercise(lanes.size(), threads, [&](std::size_t f, std::size_t b) {
    const std::size_t first = b * kObjectiveLanes;
    squared_errors(fit_exercises_[f], &lanes[first],
                   std::min(kObjectiveLanes, lanes.size() - first), se[b * E + f].data());
  });
  for (std::size_t j = 0; j < lanes.size(); ++j) {
    double sum = 0;
    for (std::size_t e = 0; e < E; ++e)
      sum += se[(j / kObjectiveLanes) * E + e][j % kObjectiveLanes];
    out[of[j]].objective = sum / static_cast<double>(fit_samples_);
  }
}

void FastMuscleObjective::evaluate_projected_population(const std::vector<const double*>& x,
                                                        const double* force_lower,
                                                        const double* force_upper, Evaluation* out,
                                                        double* forces, int threads) const {
  using models::HillParameter;
  for (std::size_t k = 0; k < x.size(); ++k)
    for (std::size_t m = 0; m < muscles_; ++m)
      forces[k * muscles_ + m] = x[k][models::hill_index(m, HillParameter::F_CEmax)];
  std::vector<const double*> lanes;
  std::vector<std::size_t> of;
  screen_feasible(x, out, lanes, of);
  if (lanes.empty()) return;
  const std::size_t batches = (lanes.size() + kObjectiveLanes - 1) / kObjectiveLanes;
  const std::size_t E = fit_exercises_.size();
  std::vector<ForceGram> gram(batches * E);
  for_each_batch_and_exercise(lanes.size(), threads, [&](std::size_t f, std::size_t b) {
    const std::size_t first = b * kObjectiveLanes;
    ForceGram& sink = gram[b * E + f];
    const KernelExercise& e = exercises_[fit_exercises_[f]];
    sink.measured = &e.torque_Nm;
    sink.muscles = muscles_;
    run_kernel_exercise(e, muscles_, &lanes[first], std::min(kObjectiveLanes, lanes.size() - first),
                        Ts_, sink);
  });
  const std::size_t M = muscles_;
  for (std::size_t j = 0; j < lanes.size(); ++j) {
    const std::size_t l = j % kObjectiveLanes;
    double G[ForceGram::M * ForceGram::M]{}, b[ForceGram::M]{}, c = 0;
    for (std::size_t e = 0; e < E; ++e) {  // in exercise order, as evaluate_population
      const ForceGram& g = gram[(j / kObjectiveLanes) * E + e];
      for (std::size_t i = 0; i < M * M; ++i) G[i] += g.G[l][i];
      for (std::size_t i = 0; i < M; ++i) b[i] += g.b[l][i];
      c += g.yy;
    }
    // The shares were computed at x's own forces F.
    double F[ForceGram::M];
    for (std::size_t m = 0; m < M; ++m)
      F[m] = lanes[j][models::hill_index(m, HillParameter::F_CEmax)];
    out[of[j]].objective =
        project_forces(M, G, b, c, F, force_lower, force_upper, &forces[of[j] * M]) /
        static_cast<double>(fit_samples_);
  }
}

std::vector<double> FastMuscleObjective::fit_measured_torque() const {
  std::vector<double> y(fit_samples_);
  for (std::size_t f = 0; f < fit_exercises_.size(); ++f) {
    const std::vector<double>& t = exercises_[fit_exercises_[f]].torque_Nm;
    std::copy(t.begin(), t.end(), y.begin() + static_cast<std::ptrdiff_t>(fit_offsets_[f]));
  }
  return y;
}

std::vector<std::vector<double>> FastMuscleObjective::fit_shares(
    const std::vector<const double*>& points, int threads) const {
  const std::size_t P = points.size(), M = muscles_;
  // Every point's every share on all the fit samples: vector v = p * M + m.
  std::vector<std::vector<double>> share(P * M, std::vector<double>(fit_samples_));
  for_each_batch_and_exercise(P, threads, [&](std::size_t f, std::size_t b) {
    const std::size_t first = b * kObjectiveLanes, count = std::min(kObjectiveLanes, P - first);
    std::vector<double*> out(count * M);
    for (std::size_t l = 0; l < count; ++l)
      for (std::size_t m = 0; m < M; ++m)
        out[l * M + m] = share[(first + l) * M + m].data() + fit_offsets_[f];
    AllShares sink;
    sink.out = out.data();
    sink.count = count;
    sink.muscles = M;
    run_kernel_exercise(exercises_[fit_exercises_[f]], M, &points[first], count, Ts_, sink);
  });
  return share;
}

namespace {

/// The Gram matrix of the shares (upper triangle; two points' shares of one muscle are never
/// combined) and their products with the measured torque y.
void share_gram(const std::vector<std::vector<double>>& share, const std::vector<double>& y,
                std::size_t M, int threads, std::vector<double>& G, std::vector<double>& by) {
  const std::size_t V = share.size(), N = y.size();
  const auto dot = [N](const std::vector<double>& a, const std::vector<double>& b) {
    double sum = 0;
    for (std::size_t n = 0; n < N; ++n) sum += a[n] * b[n];
    return sum;
  };
  G.assign(V * V, 0.0);
  by.resize(V);
  parallel_tasks(V, threads, [&](std::size_t i) {
    by[i] = dot(share[i], y);
    for (std::size_t j = i; j < V; ++j)
      if (j == i || j % M != i % M) G[i * V + j] = dot(share[i], share[j]);
  });
}

}  // namespace

FastMuscleObjective::MuscleCombination FastMuscleObjective::best_muscle_combination(
    const std::vector<const double*>& points, const double* force_lower, const double* force_upper,
    int threads) const {
  using models::HillParameter;
  const std::size_t P = points.size(), M = muscles_;
  if (P == 0)
    throw std::invalid_argument("FastMuscleObjective::best_muscle_combination: no points");
  if (std::pow(static_cast<double>(P), static_cast<double>(M)) > 1e6)
    throw std::invalid_argument("FastMuscleObjective::best_muscle_combination: " +
                                std::to_string(P) + " points give more than 10^6 combinations");
  for (std::size_t k = 0; k < P; ++k)
    if (violation(points[k]) > 0)
      throw std::invalid_argument("FastMuscleObjective::best_muscle_combination: point " +
                                  std::to_string(k) + " is not a valid candidate");
  const std::size_t V = P * M, N = fit_samples_;
  const std::vector<double> y = fit_measured_torque();
  std::vector<double> G, by;
  share_gram(fit_shares(points, threads), y, M, threads, G, by);
  double yy = 0;
  for (std::size_t n = 0; n < N; ++n) yy += y[n] * y[n];
  MuscleCombination best{{}, {}, INFINITY};
  std::vector<std::size_t> from(M, 0);
  double g[ForceGram::M * ForceGram::M]{}, b[ForceGram::M]{}, F[ForceGram::M]{},
      forces[ForceGram::M]{};
  for (;;) {
    for (std::size_t a = 0; a < M; ++a) {
      const std::size_t va = from[a] * M + a;
      b[a] = by[va];
      F[a] = points[from[a]][models::hill_index(a, HillParameter::F_CEmax)];
      for (std::size_t c = a; c < M; ++c) {
        const std::size_t vc = from[c] * M + c;
        g[a * M + c] = G[std::min(va, vc) * V + std::max(va, vc)];
      }
    }
    const double q = project_forces(M, g, b, yy, F, force_lower, force_upper, forces);
    if (q < best.mse) {
      best.mse = q;
      best.from = from;
      best.forces.assign(forces, forces + M);
    }
    std::size_t a = M;  // the next choice, the last muscle's point fastest
    while (a > 0 && ++from[a - 1] == P) from[--a] = 0;
    if (a == 0) break;
  }
  best.mse /= static_cast<double>(N);
  return best;
}

Evaluation FastMuscleObjective::operator()(const std::vector<double>& x) const {
  if (x.size() != dimension())
    throw std::invalid_argument("FastMuscleObjective: x has " + std::to_string(x.size()) +
                                " values, expected " + std::to_string(dimension()));
  const double* p = x.data();
  Evaluation e;
  evaluate(&p, 1, &e);
  return e;
}

std::vector<double> FastMuscleObjective::torque(const std::vector<double>& x,
                                                std::size_t exercise) const {
  if (x.size() != dimension() || violation(x.data()) > 0)
    throw std::invalid_argument("FastMuscleObjective::torque: x is not a valid candidate");
  const KernelExercise& e = exercises_.at(exercise);
  std::vector<double> out(e.torque_Nm.size());
  Torque sink;
  sink.out = out.data();
  const double* p = x.data();
  run_kernel_exercise(e, muscles_, &p, 1, Ts_, sink);
  return out;
}

void FastMuscleObjective::fit_residuals(const double* const* x, std::size_t count,
                                        double* const* out) const {
  if (count == 0 || count > kObjectiveLanes)
    throw std::invalid_argument("FastMuscleObjective::fit_residuals: count must be 1..8");
  fit_residuals_population(std::vector<const double*>(x, x + count),
                           std::vector<double*>(out, out + count), 1);
}

void FastMuscleObjective::fit_residuals_population(const std::vector<const double*>& x,
                                                   const std::vector<double*>& out,
                                                   int threads) const {
  if (out.size() != x.size())
    throw std::invalid_argument(
        "FastMuscleObjective::fit_residuals_population: one output per point");
  for_each_batch_and_exercise(x.size(), threads, [&](std::size_t f, std::size_t b) {
    const std::size_t first = b * kObjectiveLanes;
    Residuals sink;
    sink.out = &out[first];
    sink.count = std::min(kObjectiveLanes, x.size() - first);
    sink.offset = fit_offsets_[f];
    const KernelExercise& e = exercises_[fit_exercises_[f]];
    sink.measured = &e.torque_Nm;
    run_kernel_exercise(e, muscles_, &x[first], sink.count, Ts_, sink);
  });
}

namespace {

/// Per muscle, batches of its moved points behind x itself in lane 0 (a muscle without a moved
/// point still gets one batch: its share at x is part of the residuals).
struct DifferenceBatch {
  std::size_t muscle;
  std::vector<std::size_t> points;  ///< indices into columns
};

std::vector<DifferenceBatch> difference_batches(const std::vector<std::size_t>& columns,
                                                std::size_t muscles) {
  std::vector<DifferenceBatch> batches;
  for (std::size_t m = 0; m < muscles; ++m) {
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] / models::kHillParameterCount == m) mine.push_back(k);
    std::size_t i = 0;
    do {
      const std::size_t end = std::min(mine.size(), i + kObjectiveLanes - 1);
      batches.push_back(
          {m, std::vector<std::size_t>(mine.begin() + static_cast<std::ptrdiff_t>(i),
                                       mine.begin() + static_cast<std::ptrdiff_t>(end))});
      i = end;
    } while (i < mine.size());
  }
  return batches;
}

void check_difference_columns(std::size_t D, const std::vector<std::size_t>& columns,
                              const std::vector<double>& steps, const std::vector<double*>& J) {
  const std::size_t K = columns.size();
  if (steps.size() != K || J.size() != K)
    throw std::invalid_argument(
        "FastMuscleObjective::fit_residuals_and_differences: one step and one column per "
        "parameter");
  for (std::size_t k = 0; k < K; ++k)
    if (columns[k] >= D || !(steps[k] != 0.0) || !std::isfinite(steps[k]))
      throw std::invalid_argument("FastMuscleObjective::fit_residuals_and_differences: column " +
                                  std::to_string(columns[k]) + " with step " +
                                  std::to_string(steps[k]) + " (need a parameter index below " +
                                  std::to_string(D) + " and a finite step other than 0)");
}

}  // namespace

void FastMuscleObjective::fit_residuals_and_differences(const double* x,
                                                        const std::vector<std::size_t>& columns,
                                                        const std::vector<double>& steps, double* r,
                                                        const std::vector<double*>& J,
                                                        int threads) const {
  const std::size_t D = dimension(), K = columns.size();
  check_difference_columns(D, columns, steps, J);
  std::vector<std::vector<double>> moved(K, std::vector<double>(x, x + D));
  for (std::size_t k = 0; k < K; ++k) moved[k][columns[k]] += steps[k];
  const std::vector<DifferenceBatch> batches = difference_batches(columns, muscles_);
  // The muscles' shares at x, per fit exercise, from each muscle's first batch.
  const std::size_t E = fit_exercises_.size();
  std::vector<std::vector<std::vector<double>>> at_x(E, std::vector<std::vector<double>>(muscles_));
  // One task per (fit exercise, batch), the longest exercises first.
  parallel_tasks(batches.size() * E, threads, [&](std::size_t t) {
    const std::size_t f = by_length_[t / batches.size()];
    const DifferenceBatch& batch = batches[t % batches.size()];
    const KernelExercise& e = exercises_[fit_exercises_[f]];
    const std::size_t N = e.torque_Nm.size(), offset = fit_offsets_[f];
    std::vector<const double*> lanes{x};
    for (std::size_t k : batch.points) lanes.push_back(moved[k].data());
    std::vector<std::vector<double>> share(lanes.size(), std::vector<double>(N));
    std::vector<double*> out;
    for (auto& v : share) out.push_back(v.data());
    Shares sink;
    sink.out = out.data();
    sink.count = lanes.size();
    run_kernel_exercise_muscle(e, batch.muscle, lanes.data(), lanes.size(), Ts_, sink);
    for (std::size_t i = 0; i < batch.points.size(); ++i) {
      const std::size_t k = batch.points[i];
      double* column = J[k] + offset;
      for (std::size_t n = 0; n < N; ++n) column[n] = (share[i + 1][n] - share[0][n]) / steps[k];
    }
    if (&batch == &batches.front() || batches[t % batches.size() - 1].muscle != batch.muscle)
      at_x[f][batch.muscle] = std::move(share[0]);
  });
  // The residuals: the shares summed in muscle order, less the measured torque.
  for (std::size_t f = 0; f < E; ++f) {
    const std::vector<double>& y = exercises_[fit_exercises_[f]].torque_Nm;
    for (std::size_t n = 0; n < y.size(); ++n) {
      double tau = 0;
      for (std::size_t m = 0; m < muscles_; ++m) tau += at_x[f][m][n];
      r[fit_offsets_[f] + n] = tau - y[n];
    }
  }
}

}  // namespace axo::ident
