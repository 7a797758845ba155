#include "axo/ident/optim/cma_es.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/json_infinity.hpp"

namespace axo::ident {

CmaEs::CmaEs(const CmaEsSettings& s) : s_(s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CmaEs: " + what); };
  if (s.population < 0 || s.population == 1)
    bad("population must be 0 (default) or at least 2, got " + std::to_string(s.population));
  if (!(s.initial_step > 0 && s.initial_step <= 1))
    bad("initial_step must lie in (0, 1], got " + std::to_string(s.initial_step));
  if (s.max_evaluations < 1)
    bad("max_evaluations must be at least 1, got " + std::to_string(s.max_evaluations));
  if (s.stall_generations < 0)
    bad("stall_generations must be >= 0, got " + std::to_string(s.stall_generations));
  if (!(s.min_step > 0)) bad("min_step must be positive");
  if (!(s.penalty >= 0)) bad("penalty must be >= 0");
  if (s.threads < 1) bad("threads must be at least 1, got " + std::to_string(s.threads));
}

namespace {

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  return std::vector<double>(m.data(), m.data() + m.size());
}

void from_json(const nlohmann::json& j, Eigen::MatrixXd& m) {
  const auto v = j.get<std::vector<double>>();
  if (v.size() != static_cast<std::size_t>(m.size()))
    throw std::invalid_argument("CmaEs::minimize: a resume state of another dimension");
  std::copy(v.begin(), v.end(), m.data());
}

nlohmann::json to_json(const Evaluation& e) { return {e.objective, e.violation}; }
Evaluation evaluation_of(const nlohmann::json& j) {
  return {number_or_infinity(j.at(0)), number_or_infinity(j.at(1))};
}

}  // namespace

CmaEsResult CmaEs::minimize(const BatchBlackBox& f, std::size_t batch,
                            const std::vector<double>& lo, const std::vector<double>& hi,
                            const std::function<void(long, const Evaluation&)>& on_gen,
                            const CmaEsControl& control) const {
  if (batch < 1) throw std::invalid_argument("CmaEs::minimize: batch must be at least 1");
  const int threads = s_.threads;
  return minimize_population(
      [&f, batch, threads](const std::vector<std::vector<double>>& x,
                           std::vector<Evaluation>& out) {
        evaluate_batched(f, batch, threads, x, out);
      },
      batch, lo, hi, on_gen, control);
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

void check_arguments(const CmaEsSettings& s, std::size_t batch, const std::vector<double>& lo,
                     const std::vector<double>& hi) {
  if (lo.empty() || lo.size() != hi.size())
    throw std::invalid_argument("CmaEs::minimize: bounds empty or of different sizes");
  for (std::size_t d = 0; d < lo.size(); ++d)
    if (!(lo[d] < hi[d]))
      throw std::invalid_argument("CmaEs::minimize: bound " + std::to_string(d) +
                                  " needs lower < upper");
  if (batch < 1) throw std::invalid_argument("CmaEs::minimize: batch must be at least 1");
  if (!s.initial_mean.empty() &&
      (s.initial_mean.size() != lo.size() || s.initial_steps.size() != lo.size()))
    throw std::invalid_argument("CmaEs::minimize: initial_mean and initial_steps need " +
                                std::to_string(lo.size()) + " values each");
  for (double st : s.initial_steps)
    if (!(st > 0)) throw std::invalid_argument("CmaEs::minimize: initial_steps must be positive");
}

/// One run's strategy parameters (Hansen's defaults for its population lambda; sep-CMA-ES's
/// faster learning rates with a diagonal covariance).
struct RunConstants {
  int lambda{}, mu{};
  VectorXd w;
  double mueff{}, cc{}, cs{}, c1{}, cmu{}, damps{}, chiN{};
  int stall{};

  RunConstants(int lambda_, int D, const CmaEsSettings& s) : lambda(lambda_), mu(lambda_ / 2) {
    const double Dd = D;
    w.resize(mu);
    for (int i = 0; i < mu; ++i) w[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
    w /= w.sum();
    mueff = 1.0 / w.squaredNorm();
    cc = (4 + mueff / Dd) / (Dd + 4 + 2 * mueff / Dd);
    cs = (mueff + 2) / (Dd + mueff + 5);
    const double sep = s.diagonal ? (Dd + 2) / 3 : 1.0;  // sep-CMA-ES (Ros & Hansen 2008)
    c1 = std::min(1.0, sep * 2 / ((Dd + 1.3) * (Dd + 1.3) + mueff));
    cmu = std::min(1 - c1, sep * 2 * (mueff - 2 + 1 / mueff) / ((Dd + 2) * (Dd + 2) + mueff));
    damps = 1 + 2 * std::max(0.0, std::sqrt((mueff - 1) / (Dd + 1)) - 1) + cs;
    chiN = std::sqrt(Dd) * (1 - 1 / (4 * Dd) + 1 / (21 * Dd * Dd));
    stall = s.stall_generations > 0 ? s.stall_generations : 10 + static_cast<int>(30 * Dd / lambda);
  }
};

/// One run's state: the distribution and the run's best so far.
struct RunState {
  VectorXd mean, pc, ps, Dg;
  MatrixXd C, B;
  double sigma{};
  Evaluation best{INFINITY, INFINITY};
  std::vector<double> best_x;
  int since_improvement{0}, generation{0};
  long start_evaluations{};
};

/// A fresh run: the mean uniform in the unit box (or the prior's, on the first run), sigma the
/// initial step, C the identity (or diagonal with the prior's steps, sigma their largest).
RunState fresh_run(const CmaEsSettings& s, int restart, int D, RandomStream& rng,
                   const std::vector<double>& lo, const std::vector<double>& hi, long evaluations) {
  RunState r;
  r.start_evaluations = evaluations;
  r.mean.resize(D);
  for (int d = 0; d < D; ++d) r.mean[d] = rng.uniform();
  r.sigma = s.initial_step;
  r.pc = VectorXd::Zero(D);
  r.ps = VectorXd::Zero(D);
  r.C = MatrixXd::Identity(D, D);
  r.B = r.C;
  r.Dg = VectorXd::Ones(D);
  if (restart == 0 && !s.initial_mean.empty()) {
    VectorXd step(D);
    for (int d = 0; d < D; ++d) {
      const double range = hi[d] - lo[d];
      r.mean[d] = std::clamp((s.initial_mean[d] - lo[d]) / range, 0.0, 1.0);
      step[d] = std::clamp(s.initial_steps[d] / range, 1e-6, 1.0);
    }
    r.sigma = step.maxCoeff();
    r.Dg = step / r.sigma;
    r.C = r.Dg.cwiseAbs2().asDiagonal();
  }
  return r;
}

/// The run's state from a resume snapshot (its constants are recomputed).
void restore_run(const nlohmann::json& j, RunState& r, RandomStream& rng) {
  const int D = static_cast<int>(r.mean.size());
  r.generation = j.at("generation");
  r.start_evaluations = j.value("run_start_evaluations", r.start_evaluations);
  r.since_improvement = j.at("since_improvement");
  r.sigma = j.at("sigma");
  r.best = evaluation_of(j.at("run_best"));
  if (j.contains("run_best_x")) r.best_x = j.at("run_best_x").get<std::vector<double>>();
  MatrixXd m(D, 1);
  from_json(j.at("mean"), m);
  r.mean = m;
  from_json(j.at("pc"), m);
  r.pc = m;
  from_json(j.at("ps"), m);
  r.ps = m;
  from_json(j.at("Dg"), m);
  r.Dg = m;
  from_json(j.at("C"), r.C);
  from_json(j.at("B"), r.B);
  rng.restore(j.at("rng"));
}

/// The whole search's state between two generations: what a resume needs.
nlohmann::json snapshot(const CmaEsResult& out, const RunState& r, int restart, int doublings,
                        const RandomStream& rng) {
  return {{"restart", restart},
          {"doublings", doublings},
          {"run_start_evaluations", r.start_evaluations},
          {"generation", r.generation},
          {"since_improvement", r.since_improvement},
          {"sigma", r.sigma},
          {"run_best", to_json(r.best)},
          {"run_best_x", r.best_x},
          {"restart_best", out.restart_best},
          {"mean", to_json(r.mean)},
          {"pc", to_json(r.pc)},
          {"ps", to_json(r.ps)},
          {"Dg", to_json(r.Dg)},
          {"C", to_json(r.C)},
          {"B", to_json(r.B)},
          {"rng", rng.state()},
          {"best", to_json(out.best)},
          {"x", out.x},
          {"evaluations", out.evaluations},
          {"restarts", out.restarts},
          {"best_per_generation", out.best_per_generation}};
}

/// One generation's samples: y = B D n, z = mean + sigma y in the unit box (clamped into it for
/// x, the distance outside kept as the penalty).
struct Generation {
  std::vector<VectorXd> z, y;
  std::vector<std::vector<double>> xs;
  std::vector<Evaluation> fx;
  std::vector<double> penalty;
  std::vector<int> order;  ///< the samples ranked best first
  explicit Generation(int lambda) : z(lambda), y(lambda), xs(lambda), fx(lambda), penalty(lambda) {}
};

void sample(const RunState& r, int lambda, RandomStream& rng, const std::vector<double>& lo,
            const std::vector<double>& hi, Generation& g) {
  const int D = static_cast<int>(r.mean.size());
  for (int k = 0; k < lambda; ++k) {
    VectorXd n(D);
    for (int d = 0; d < D; ++d) n[d] = rng.normal();
    g.y[k] = r.B * (r.Dg.asDiagonal() * n);
    g.z[k] = r.mean + r.sigma * g.y[k];
    g.xs[k].resize(D);
    double dist = 0;
    for (int d = 0; d < D; ++d) {
      g.xs[k][d] = lo[d] + std::clamp(g.z[k][d], 0.0, 1.0) * (hi[d] - lo[d]);
      const double e = g.z[k][d] - std::clamp(g.z[k][d], 0.0, 1.0);
      dist += e * e;
    }
    g.penalty[k] = dist;
  }
}

/// Ranking by Deb's rules on the penalised objective; the overall and the run's best updated.
void rank(const CmaEsSettings& s, Generation& g, CmaEsResult& out, RunState& r) {
  const int lambda = static_cast<int>(g.fx.size());
  g.order.resize(lambda);
  std::iota(g.order.begin(), g.order.end(), 0);
  auto ranked = [&](int k) {
    Evaluation e = g.fx[k];
    if (e.violation <= 0) e.objective += s.penalty * g.penalty[k] * std::abs(e.objective);
    return e;
  };
  std::stable_sort(g.order.begin(), g.order.end(),
                   [&](int a, int c) { return better(ranked(a), ranked(c)); });
  for (int k = 0; k < lambda; ++k)
    if (better(g.fx[k], out.best)) {
      out.best = g.fx[k];
      out.x = g.xs[k];
    }
  const double before = r.best.objective;
  if (better(g.fx[g.order[0]], r.best)) {
    r.best = g.fx[g.order[0]];
    r.best_x = g.xs[g.order[0]];
  }
  r.since_improvement = r.best.objective < before - 1e-6 * std::abs(before) || r.generation == 0
                            ? 0
                            : r.since_improvement + 1;
}

/// Recombination and adaptation of the mean, the paths, C and sigma.
void adapt(const CmaEsSettings& s, const RunConstants& k, const Generation& g, RunState& r) {
  const int D = static_cast<int>(r.mean.size());
  const double Dd = D;
  VectorXd yw = VectorXd::Zero(D);
  for (int i = 0; i < k.mu; ++i) yw += k.w[i] * g.y[g.order[i]];
  r.mean += r.sigma * yw;
  const VectorXd invsqrt_yw = r.B * (r.Dg.cwiseInverse().asDiagonal() * (r.B.transpose() * yw));
  r.ps = (1 - k.cs) * r.ps + std::sqrt(k.cs * (2 - k.cs) * k.mueff) * invsqrt_yw;
  const double ps_norm = r.ps.norm();
  const bool hsig = ps_norm / std::sqrt(1 - std::pow(1 - k.cs, 2 * (r.generation + 1))) / k.chiN <
                    1.4 + 2 / (Dd + 1);
  r.pc = (1 - k.cc) * r.pc + (hsig ? std::sqrt(k.cc * (2 - k.cc) * k.mueff) : 0.0) * yw;
  MatrixXd rank_mu = MatrixXd::Zero(D, D);
  for (int i = 0; i < k.mu; ++i) rank_mu += k.w[i] * g.y[g.order[i]] * g.y[g.order[i]].transpose();
  r.C = (1 - k.c1 - k.cmu) * r.C +
        k.c1 * (r.pc * r.pc.transpose() + (hsig ? 0.0 : k.cc * (2 - k.cc)) * r.C) + k.cmu * rank_mu;
  r.sigma *= std::exp((k.cs / k.damps) * (ps_norm / k.chiN - 1));
  r.sigma = std::min(r.sigma, 1.0);
  if (s.diagonal) {
    const VectorXd diag = r.C.diagonal();
    r.C = diag.asDiagonal();
    r.Dg = diag.cwiseMax(1e-30).cwiseSqrt();
  } else {
    r.C = 0.5 * (r.C + r.C.transpose());
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(r.C);
    r.B = es.eigenvectors();
    r.Dg = es.eigenvalues().cwiseMax(1e-30).cwiseSqrt();
  }
  ++r.generation;
}

/// The overall result read back from a resume snapshot.
void restore_result(const nlohmann::json& j, CmaEsResult& out, int& first_restart, int& doublings) {
  first_restart = j.at("restart");
  doublings = j.value("doublings", first_restart);
  out.best = evaluation_of(j.at("best"));
  out.x = j.at("x").get<std::vector<double>>();
  out.evaluations = j.at("evaluations");
  out.restarts = j.at("restarts");
  out.best_per_generation = numbers_or_infinity(j.at("best_per_generation"));
  if (j.contains("restart_best"))
    out.restart_best = j.at("restart_best").get<std::vector<std::vector<double>>>();
}

}  // namespace

CmaEsResult CmaEs::minimize_population(const PopulationEvaluator& f, std::size_t batch,
                                       const std::vector<double>& lo, const std::vector<double>& hi,
                                       const std::function<void(long, const Evaluation&)>& on_gen,
                                       const CmaEsControl& control) const {
  check_arguments(s_, batch, lo, hi);
  const int D = static_cast<int>(lo.size());
  RandomStream rng(derive_seed(s_.seed, "cma-es"));
  CmaEsResult out;
  out.best = {INFINITY, INFINITY};
  int lambda0 = s_.population > 0 ? s_.population : 4 + static_cast<int>(3 * std::log(double(D)));
  const int b = static_cast<int>(batch);
  lambda0 = (lambda0 + b - 1) / b * b;
  const nlohmann::json* resume = control.resume;
  int first_restart = 0;
  int doublings = 0;  // IPOP: the population doubles after a run that converged or stalled
  if (resume) restore_result(*resume, out, first_restart, doublings);
  for (int restart = first_restart; out.evaluations < s_.max_evaluations; ++restart) {
    const RunConstants k(lambda0 << std::min(doublings, 6), D, s_);
    bool cut = false;  // this run ended on its own budget (run_evaluations), not converged
    RunState r = fresh_run(s_, restart, D, rng, lo, hi, out.evaluations);
    if (resume) {  // the restart's constants are recomputed; its state comes from the snapshot
      restore_run(*resume, r, rng);
      resume = nullptr;
    }
    Generation g(k.lambda);
    while (out.evaluations < s_.max_evaluations) {
      if (control.stop && control.stop->load()) {
        out.interrupted = true;
        out.restarts = restart;
        out.state = snapshot(out, r, restart, doublings, rng);
        return out;
      }
      sample(r, k.lambda, rng, lo, hi, g);
      f(g.xs, g.fx);
      out.evaluations += k.lambda;
      rank(s_, g, out, r);
      out.best_per_generation.push_back(out.best.objective);
      if (on_gen) on_gen(out.evaluations, out.best);
      if (control.on_best_point && !out.x.empty()) control.on_best_point(out.x);
      adapt(s_, k, g, r);
      const double max_step = r.sigma * r.Dg.maxCoeff();
      if (max_step < s_.min_step || r.since_improvement >= k.stall ||
          r.Dg.maxCoeff() > 1e7 * r.Dg.minCoeff())
        break;
      if (s_.run_evaluations > 0 && out.evaluations - r.start_evaluations >= s_.run_evaluations) {
        cut = true;
        break;
      }
    }
    out.restarts = restart;
    if (r.best.violation <= 0 && !r.best_x.empty()) out.restart_best.push_back(r.best_x);
    if (!cut) ++doublings;
  }
  return out;
}

CmaEsOptimizer::CmaEsOptimizer(const CmaEsSettings& settings) : s_(settings) {
  (void)CmaEs(settings);  // validates every setting
}

nlohmann::json CmaEsOptimizer::settings() const {
  nlohmann::json out = {{"cmaes_population", s_.population},
                        {"cmaes_initial_step", s_.initial_step},
                        {"cmaes_evaluations", s_.max_evaluations}};
  if (s_.early_fit_samples > 0) out["cmaes_early_fit_samples"] = s_.early_fit_samples;
  if (s_.early_min_record_samples > 0)
    out["cmaes_early_min_exercise_samples"] = s_.early_min_record_samples;
  if (s_.early_projection) out["cmaes_early_projected_forces"] = true;
  if (s_.run_evaluations > 0) out["cmaes_run_evaluations"] = s_.run_evaluations;
  if (s_.diagonal) out["cmaes_covariance"] = "diagonal";
  // Only with a prior: without one the record is what it always was.
  if (!s_.initial_mean.empty())
    out["cmaes_start"] = {{"mean", s_.initial_mean}, {"steps", s_.initial_steps}};
  return out;
}

std::string CmaEsOptimizer::describe_state(const nlohmann::json& state) const {
  return "CMA-ES evaluation " + std::to_string(state.at("state").at("evaluations").get<long>());
}

OptimizerResult CmaEsOptimizer::minimize(const Problem& problem, const OptimizerRun& run) const {
  CmaEsSettings cs = s_;
  cs.seed = run.seed;
  cs.threads = run.threads;
  std::vector<double> spent;
  if (run.resume) spent = run.resume->at("spent").get<std::vector<double>>();
  const CmaEsControl control{run.stop, run.resume ? &run.resume->at("state") : nullptr,
                             run.on_best_point};
  const CmaEsResult r = CmaEs(cs).minimize_population(
      problem.population_evaluator(run.threads), problem.batch_size(), problem.lower(),
      problem.upper(),
      [&](long evaluations, const Evaluation& best) {
        spent.push_back(static_cast<double>(evaluations));
        if (run.on_progress)
          run.on_progress(static_cast<double>(evaluations), best,
                          "generation " + std::to_string(spent.size()));
      },
      control);
  OptimizerResult out{r.x,           r.best, r.evaluations, r.best_per_generation, spent,
                      r.interrupted, {},     r.restart_best};
  if (r.interrupted) out.state = {{"state", r.state}, {"spent", spent}};
  return out;
}

}  // namespace axo::ident
