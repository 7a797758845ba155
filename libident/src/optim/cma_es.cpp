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

CmaEsResult CmaEs::minimize_population(const PopulationEvaluator& f, std::size_t batch,
                                       const std::vector<double>& lo, const std::vector<double>& hi,
                                       const std::function<void(long, const Evaluation&)>& on_gen,
                                       const CmaEsControl& control) const {
  if (lo.empty() || lo.size() != hi.size())
    throw std::invalid_argument("CmaEs::minimize: bounds empty or of different sizes");
  for (std::size_t d = 0; d < lo.size(); ++d)
    if (!(lo[d] < hi[d]))
      throw std::invalid_argument("CmaEs::minimize: bound " + std::to_string(d) +
                                  " needs lower < upper");
  if (batch < 1) throw std::invalid_argument("CmaEs::minimize: batch must be at least 1");
  if (!s_.initial_mean.empty() &&
      (s_.initial_mean.size() != lo.size() || s_.initial_steps.size() != lo.size()))
    throw std::invalid_argument("CmaEs::minimize: initial_mean and initial_steps need " +
                                std::to_string(lo.size()) + " values each");
  for (double st : s_.initial_steps)
    if (!(st > 0)) throw std::invalid_argument("CmaEs::minimize: initial_steps must be positive");
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const int D = static_cast<int>(lo.size());
  const double Dd = D;
  RandomStream rng(derive_seed(s_.seed, "cma-es"));
  CmaEsResult out;
  out.best = {INFINITY, INFINITY};
  int lambda0 = s_.population > 0 ? s_.population : 4 + static_cast<int>(3 * std::log(Dd));
  const int b = static_cast<int>(batch);
  lambda0 = (lambda0 + b - 1) / b * b;
  auto to_real = [&](const VectorXd& z, std::vector<double>& x) {
    x.resize(D);
    for (int d = 0; d < D; ++d) x[d] = lo[d] + std::clamp(z[d], 0.0, 1.0) * (hi[d] - lo[d]);
  };
  const nlohmann::json* resume = control.resume;
  int first_restart = 0;
  int doublings = 0;  // IPOP: the population doubles after a run that converged or stalled
  if (resume) {
    const nlohmann::json& r = *resume;
    first_restart = r.at("restart");
    doublings = r.value("doublings", first_restart);
    out.best = evaluation_of(r.at("best"));
    out.x = r.at("x").get<std::vector<double>>();
    out.evaluations = r.at("evaluations");
    out.restarts = r.at("restarts");
    out.best_per_generation = numbers_or_infinity(r.at("best_per_generation"));
    if (r.contains("restart_best"))
      out.restart_best = r.at("restart_best").get<std::vector<std::vector<double>>>();
  }
  for (int restart = first_restart; out.evaluations < s_.max_evaluations; ++restart) {
    const int lambda = lambda0 << std::min(doublings, 6);
    long run_start_evaluations = out.evaluations;
    bool cut = false;  // this run ended on its own budget (run_evaluations), not converged
    const int mu = lambda / 2;
    VectorXd w(mu);
    for (int i = 0; i < mu; ++i) w[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
    w /= w.sum();
    const double mueff = 1.0 / w.squaredNorm();
    const double cc = (4 + mueff / Dd) / (Dd + 4 + 2 * mueff / Dd);
    const double cs = (mueff + 2) / (Dd + mueff + 5);
    const double sep = s_.diagonal ? (Dd + 2) / 3 : 1.0;  // sep-CMA-ES (Ros & Hansen 2008)
    const double c1 = std::min(1.0, sep * 2 / ((Dd + 1.3) * (Dd + 1.3) + mueff));
    const double cmu =
        std::min(1 - c1, sep * 2 * (mueff - 2 + 1 / mueff) / ((Dd + 2) * (Dd + 2) + mueff));
    const double damps = 1 + 2 * std::max(0.0, std::sqrt((mueff - 1) / (Dd + 1)) - 1) + cs;
    const double chiN = std::sqrt(Dd) * (1 - 1 / (4 * Dd) + 1 / (21 * Dd * Dd));
    const int stall =
        s_.stall_generations > 0 ? s_.stall_generations : 10 + static_cast<int>(30 * Dd / lambda);
    VectorXd mean(D);
    for (int d = 0; d < D; ++d) mean[d] = rng.uniform();
    double sigma = s_.initial_step;
    VectorXd pc = VectorXd::Zero(D), ps = VectorXd::Zero(D);
    MatrixXd C = MatrixXd::Identity(D, D), B = C;
    VectorXd Dg = VectorXd::Ones(D);
    if (restart == 0 && !s_.initial_mean.empty()) {
      // The prior: its mean, and C diagonal with the prior's steps (sigma their largest).
      VectorXd step(D);
      for (int d = 0; d < D; ++d) {
        const double range = hi[d] - lo[d];
        mean[d] = std::clamp((s_.initial_mean[d] - lo[d]) / range, 0.0, 1.0);
        step[d] = std::clamp(s_.initial_steps[d] / range, 1e-6, 1.0);
      }
      sigma = step.maxCoeff();
      Dg = step / sigma;
      C = Dg.cwiseAbs2().asDiagonal();
    }
    Evaluation run_best{INFINITY, INFINITY};
    std::vector<double> run_best_x;
    int since_improvement = 0, gen = 0;
    std::vector<VectorXd> z(lambda), y(lambda);
    std::vector<std::vector<double>> xs(lambda);
    std::vector<Evaluation> fx(lambda);
    std::vector<double> pen(lambda);
    if (resume) {  // the restart's constants are recomputed; its state comes from the snapshot
      const nlohmann::json& r = *resume;
      gen = r.at("generation");
      run_start_evaluations = r.value("run_start_evaluations", run_start_evaluations);
      since_improvement = r.at("since_improvement");
      sigma = r.at("sigma");
      run_best = evaluation_of(r.at("run_best"));
      if (r.contains("run_best_x")) run_best_x = r.at("run_best_x").get<std::vector<double>>();
      MatrixXd m(D, 1);
      from_json(r.at("mean"), m);
      mean = m;
      from_json(r.at("pc"), m);
      pc = m;
      from_json(r.at("ps"), m);
      ps = m;
      from_json(r.at("Dg"), m);
      Dg = m;
      from_json(r.at("C"), C);
      from_json(r.at("B"), B);
      rng.restore(r.at("rng"));
      resume = nullptr;
    }
    while (out.evaluations < s_.max_evaluations) {
      if (control.stop && control.stop->load()) {
        out.interrupted = true;
        out.restarts = restart;
        out.state = {{"restart", restart},
                     {"doublings", doublings},
                     {"run_start_evaluations", run_start_evaluations},
                     {"generation", gen},
                     {"since_improvement", since_improvement},
                     {"sigma", sigma},
                     {"run_best", to_json(run_best)},
                     {"run_best_x", run_best_x},
                     {"restart_best", out.restart_best},
                     {"mean", to_json(mean)},
                     {"pc", to_json(pc)},
                     {"ps", to_json(ps)},
                     {"Dg", to_json(Dg)},
                     {"C", to_json(C)},
                     {"B", to_json(B)},
                     {"rng", rng.state()},
                     {"best", to_json(out.best)},
                     {"x", out.x},
                     {"evaluations", out.evaluations},
                     {"restarts", out.restarts},
                     {"best_per_generation", out.best_per_generation}};
        return out;
      }
      for (int k = 0; k < lambda; ++k) {
        VectorXd n(D);
        for (int d = 0; d < D; ++d) n[d] = rng.normal();
        y[k] = B * (Dg.asDiagonal() * n);
        z[k] = mean + sigma * y[k];
        to_real(z[k], xs[k]);
        double dist = 0;
        for (int d = 0; d < D; ++d) {
          const double e = z[k][d] - std::clamp(z[k][d], 0.0, 1.0);
          dist += e * e;
        }
        pen[k] = dist;
      }
      f(xs, fx);
      out.evaluations += lambda;
      // Ranking: Deb's rules on the penalised objective.
      std::vector<int> order(lambda);
      std::iota(order.begin(), order.end(), 0);
      auto ranked = [&](int k) {
        Evaluation e = fx[k];
        if (e.violation <= 0) e.objective += s_.penalty * pen[k] * std::abs(e.objective);
        return e;
      };
      std::stable_sort(order.begin(), order.end(),
                       [&](int a, int c) { return better(ranked(a), ranked(c)); });
      for (int k = 0; k < lambda; ++k)
        if (better(fx[k], out.best)) {
          out.best = fx[k];
          out.x = xs[k];
        }
      const double before = run_best.objective;
      if (better(fx[order[0]], run_best)) {
        run_best = fx[order[0]];
        run_best_x = xs[order[0]];
      }
      since_improvement = run_best.objective < before - 1e-6 * std::abs(before) || gen == 0
                              ? 0
                              : since_improvement + 1;
      out.best_per_generation.push_back(out.best.objective);
      if (on_gen) on_gen(out.evaluations, out.best);
      if (control.on_best_point && !out.x.empty()) control.on_best_point(out.x);
      // Recombination and adaptation.
      VectorXd yw = VectorXd::Zero(D);
      for (int i = 0; i < mu; ++i) yw += w[i] * y[order[i]];
      mean += sigma * yw;
      const VectorXd invsqrt_yw = B * (Dg.cwiseInverse().asDiagonal() * (B.transpose() * yw));
      ps = (1 - cs) * ps + std::sqrt(cs * (2 - cs) * mueff) * invsqrt_yw;
      const double ps_norm = ps.norm();
      const bool hsig =
          ps_norm / std::sqrt(1 - std::pow(1 - cs, 2 * (gen + 1))) / chiN < 1.4 + 2 / (Dd + 1);
      pc = (1 - cc) * pc + (hsig ? std::sqrt(cc * (2 - cc) * mueff) : 0.0) * yw;
      MatrixXd rank_mu = MatrixXd::Zero(D, D);
      for (int i = 0; i < mu; ++i) rank_mu += w[i] * y[order[i]] * y[order[i]].transpose();
      C = (1 - c1 - cmu) * C + c1 * (pc * pc.transpose() + (hsig ? 0.0 : cc * (2 - cc)) * C) +
          cmu * rank_mu;
      sigma *= std::exp((cs / damps) * (ps_norm / chiN - 1));
      sigma = std::min(sigma, 1.0);
      if (s_.diagonal) {
        const VectorXd diag = C.diagonal();
        C = diag.asDiagonal();
        Dg = diag.cwiseMax(1e-30).cwiseSqrt();
      } else {
        C = 0.5 * (C + C.transpose());
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(C);
        B = es.eigenvectors();
        Dg = es.eigenvalues().cwiseMax(1e-30).cwiseSqrt();
      }
      ++gen;
      const double max_step = sigma * Dg.maxCoeff();
      if (max_step < s_.min_step || since_improvement >= stall ||
          Dg.maxCoeff() > 1e7 * Dg.minCoeff())
        break;
      if (s_.run_evaluations > 0 && out.evaluations - run_start_evaluations >= s_.run_evaluations) {
        cut = true;
        break;
      }
    }
    out.restarts = restart;
    if (run_best.violation <= 0 && !run_best_x.empty()) out.restart_best.push_back(run_best_x);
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
