#include "axo/ident/optim/particle_swarm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/run/interrupt.hpp"

namespace axo::ident {

ParticleSwarm::ParticleSwarm(const PsoSettings& s) : s_(s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("ParticleSwarm: " + what); };
  if (s.particles < 2) bad("particles must be at least 2, got " + std::to_string(s.particles));
  if (s.generations < 1)
    bad("generations must be at least 1, got " + std::to_string(s.generations));
  if (!(s.omega > 0 && s.omega < 1))
    bad("omega must lie in (0, 1), got " + std::to_string(s.omega));
  if (!(s.eta1 >= 0 && s.eta1 <= 4)) bad("eta1 must lie in [0, 4], got " + std::to_string(s.eta1));
  if (!(s.eta2 >= 0 && s.eta2 <= 4)) bad("eta2 must lie in [0, 4], got " + std::to_string(s.eta2));
  if (!(s.max_velocity > 0 && s.max_velocity <= 1))
    bad("max_velocity must lie in (0, 1], got " + std::to_string(s.max_velocity));
  if (s.neighbours < 1 || s.neighbours >= s.particles)
    bad("neighbours must lie in [1, particles), got " + std::to_string(s.neighbours));
  if (s.threads < 1) bad("threads must be at least 1, got " + std::to_string(s.threads));
}

PsoResult ParticleSwarm::minimize(
    const BlackBox& f, const std::vector<double>& lo, const std::vector<double>& hi,
    const std::function<void(int, const Evaluation&)>& on_generation) const {
  const BatchBlackBox one = [&](const double* const* x, std::size_t count, Evaluation* out) {
    for (std::size_t k = 0; k < count; ++k) out[k] = f(std::vector<double>(x[k], x[k] + lo.size()));
  };
  return minimize(one, 1, lo, hi, on_generation);
}

PsoResult ParticleSwarm::minimize(
    const BatchBlackBox& f, std::size_t batch, const std::vector<double>& lo,
    const std::vector<double>& hi,
    const std::function<void(int, const Evaluation&)>& on_generation) const {
  if (batch < 1) throw std::invalid_argument("ParticleSwarm::minimize: batch must be at least 1");
  const int threads = s_.threads;
  return minimize_population(
      [&f, batch, threads](const std::vector<std::vector<double>>& x,
                           std::vector<Evaluation>& out) {
        evaluate_batched(f, batch, threads, x, out);
      },
      lo, hi, on_generation);
}

PsoResult ParticleSwarm::minimize_population(
    const PopulationEvaluator& f, const std::vector<double>& lo, const std::vector<double>& hi,
    const std::function<void(int, const Evaluation&)>& on_generation) const {
  if (lo.empty() || lo.size() != hi.size())
    throw std::invalid_argument("ParticleSwarm::minimize: bounds empty or of different sizes");
  for (std::size_t d = 0; d < lo.size(); ++d)
    if (!(lo[d] < hi[d]))
      throw std::invalid_argument("ParticleSwarm::minimize: bound " + std::to_string(d) +
                                  " needs lower < upper");
  const std::size_t n = static_cast<std::size_t>(s_.particles), D = lo.size();
  std::vector<RandomStream> rng;
  for (std::size_t p = 0; p < n; ++p)
    rng.emplace_back(derive_seed(s_.seed, "particle " + std::to_string(p)));
  std::vector<std::vector<double>> x(n, std::vector<double>(D)), v = x, pbest;
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t d = 0; d < D; ++d) {
      const double range = hi[d] - lo[d];
      x[p][d] = rng[p].uniform(lo[d], hi[d]);
      v[p][d] = s_.max_velocity * range * rng[p].uniform(-1.0, 1.0);
    }
  std::vector<Evaluation> fx(n), fp(n);
  PsoResult out;
  auto evaluate_all = [&]() {
    f(x, fx);
    out.evaluations += static_cast<long>(n);
  };
  evaluate_all();
  pbest = x;
  fp = fx;
  std::size_t g_best = 0;
  for (std::size_t p = 1; p < n; ++p)
    if (better(fp[p], fp[g_best])) g_best = p;
  for (int gen = 0; gen < s_.generations; ++gen) {
    for (std::size_t p = 0; p < n; ++p) {
      // lbest: the best personal best in the ring neighbourhood of p.
      std::size_t l = p;
      for (int k = 1; k <= s_.neighbours / 2 + s_.neighbours % 2; ++k)
        for (std::size_t q : {(p + k) % n, (p + n - k % n) % n})
          if (better(fp[q], fp[l])) l = q;
      for (std::size_t d = 0; d < D; ++d) {
        const double range = hi[d] - lo[d], vmax = s_.max_velocity * range;
        const double r1 = rng[p].uniform(), r2 = rng[p].uniform();
        double nv = s_.omega * (v[p][d] + s_.eta1 * r1 * (pbest[p][d] - x[p][d]) +
                                s_.eta2 * r2 * (pbest[l][d] - x[p][d]));
        nv = std::clamp(nv, -vmax, vmax);
        double nx = x[p][d] + nv;
        if (nx < lo[d] || nx > hi[d]) {
          nx = std::clamp(nx, lo[d], hi[d]);
          nv = 0.0;
        }
        x[p][d] = nx;
        v[p][d] = nv;
      }
    }
    evaluate_all();
    for (std::size_t p = 0; p < n; ++p) {
      if (better(fx[p], fp[p])) {
        fp[p] = fx[p];
        pbest[p] = x[p];
      }
      if (better(fp[p], fp[g_best])) g_best = p;
    }
    out.best_per_generation.push_back(fp[g_best].objective);
    if (on_generation) on_generation(gen, fp[g_best]);
  }
  out.x = pbest[g_best];
  out.best = fp[g_best];
  return out;
}

PsoOptimizer::PsoOptimizer(const PsoSettings& settings) : s_(settings) {
  (void)ParticleSwarm(settings);  // validates every setting
}

nlohmann::json PsoOptimizer::settings() const {
  return {{"particles", s_.particles},
          {"generations", s_.generations},
          {"omega", s_.omega},
          {"eta1", s_.eta1},
          {"eta2", s_.eta2},
          {"max_velocity", s_.max_velocity},
          {"neighbours", s_.neighbours}};
}

OptimizerResult PsoOptimizer::minimize(const Problem& problem, const OptimizerRun& run) const {
  PsoSettings ps = s_;
  ps.seed = run.seed;
  ps.threads = run.threads;
  OptimizerResult out;
  try {
    const PsoResult r = ParticleSwarm(ps).minimize_population(
        problem.population_evaluator(run.threads), problem.lower(), problem.upper(),
        [&](int generation, const Evaluation& best) {
          if (run.on_progress)
            run.on_progress(generation + 1, best, "generation " + std::to_string(generation + 1));
          if (run.stop && run.stop->load()) throw Interrupted();
        });
    out.x = r.x;
    out.best = r.best;
    out.evaluations = r.evaluations;
    out.convergence = r.best_per_generation;
    for (std::size_t g = 0; g < r.best_per_generation.size(); ++g)
      out.convergence_evaluations.push_back(static_cast<double>(ps.particles) *
                                            static_cast<double>(g + 2));
  } catch (const Interrupted&) {
    out.interrupted = true;
  }
  return out;
}

}  // namespace axo::ident
