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

namespace {

void check_bounds(const std::vector<double>& lo, const std::vector<double>& hi) {
  if (lo.empty() || lo.size() != hi.size())
    throw std::invalid_argument("ParticleSwarm::minimize: bounds empty or of different sizes");
  for (std::size_t d = 0; d < lo.size(); ++d)
    if (!(lo[d] < hi[d]))
      throw std::invalid_argument("ParticleSwarm::minimize: bound " + std::to_string(d) +
                                  " needs lower < upper");
}

/// The swarm: positions, velocities, personal bests, each particle's own random stream.
struct Swarm {
  std::vector<RandomStream> rng;
  std::vector<std::vector<double>> x, v, pbest;
  std::vector<Evaluation> fx, fp;
};

/// lbest: the best personal best in the ring neighbourhood of p.
std::size_t ring_best(const Swarm& w, std::size_t p, int neighbours) {
  const std::size_t n = w.x.size();
  std::size_t l = p;
  for (int k = 1; k <= neighbours / 2 + neighbours % 2; ++k)
    for (std::size_t q : {(p + k) % n, (p + n - k % n) % n})
      if (better(w.fp[q], w.fp[l])) l = q;
  return l;
}

/// One particle's move toward its own and its neighbourhood's best, speed-limited; a particle
/// that would leave the box stops at its wall.
void move_particle(const PsoSettings& s, const std::vector<double>& lo,
                   const std::vector<double>& hi, std::size_t p, std::size_t l, Swarm& w) {
  for (std::size_t d = 0; d < lo.size(); ++d) {
    const double range = hi[d] - lo[d], vmax = s.max_velocity * range;
    const double r1 = w.rng[p].uniform(), r2 = w.rng[p].uniform();
    double nv = s.omega * (w.v[p][d] + s.eta1 * r1 * (w.pbest[p][d] - w.x[p][d]) +
                           s.eta2 * r2 * (w.pbest[l][d] - w.x[p][d]));
    nv = std::clamp(nv, -vmax, vmax);
    double nx = w.x[p][d] + nv;
    if (nx < lo[d] || nx > hi[d]) {
      nx = std::clamp(nx, lo[d], hi[d]);
      nv = 0.0;
    }
    w.x[p][d] = nx;
    w.v[p][d] = nv;
  }
}

}  // namespace

PsoResult ParticleSwarm::minimize_population(
    const PopulationEvaluator& f, const std::vector<double>& lo, const std::vector<double>& hi,
    const std::function<void(int, const Evaluation&)>& on_generation) const {
  check_bounds(lo, hi);
  const std::size_t n = static_cast<std::size_t>(s_.particles), D = lo.size();
  Swarm w;
  for (std::size_t p = 0; p < n; ++p)
    w.rng.emplace_back(derive_seed(s_.seed, "particle " + std::to_string(p)));
  w.x.assign(n, std::vector<double>(D));
  w.v = w.x;
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t d = 0; d < D; ++d) {
      const double range = hi[d] - lo[d];
      w.x[p][d] = w.rng[p].uniform(lo[d], hi[d]);
      w.v[p][d] = s_.max_velocity * range * w.rng[p].uniform(-1.0, 1.0);
    }
  w.fx.resize(n);
  PsoResult out;
  f(w.x, w.fx);
  out.evaluations += static_cast<long>(n);
  w.pbest = w.x;
  w.fp = w.fx;
  std::size_t g_best = 0;
  for (std::size_t p = 1; p < n; ++p)
    if (better(w.fp[p], w.fp[g_best])) g_best = p;
  for (int gen = 0; gen < s_.generations; ++gen) {
    for (std::size_t p = 0; p < n; ++p)
      move_particle(s_, lo, hi, p, ring_best(w, p, s_.neighbours), w);
    f(w.x, w.fx);
    out.evaluations += static_cast<long>(n);
    for (std::size_t p = 0; p < n; ++p) {
      if (better(w.fx[p], w.fp[p])) {
        w.fp[p] = w.fx[p];
        w.pbest[p] = w.x[p];
      }
      if (better(w.fp[p], w.fp[g_best])) g_best = p;
    }
    out.best_per_generation.push_back(w.fp[g_best].objective);
    if (on_generation) on_generation(gen, w.fp[g_best]);
  }
  out.x = w.pbest[g_best];
  out.best = w.fp[g_best];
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
