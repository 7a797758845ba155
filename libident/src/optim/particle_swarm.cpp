#include "axo/ident/optim/particle_swarm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "axo/ident/optim/random_stream.hpp"

namespace axo::ident {

bool better(const Evaluation& a, const Evaluation& b) noexcept {
  const bool fa = a.violation <= 0, fb = b.violation <= 0;
  if (fa && fb) return a.objective < b.objective;
  if (fa != fb) return fa;
  return a.violation < b.violation;
}

void evaluate_batched(const BatchBlackBox& f, std::size_t batch, int threads,
                      const std::vector<std::vector<double>>& x, std::vector<Evaluation>& out) {
  const std::size_t n = x.size(), batches = (n + batch - 1) / batch;
  const std::size_t T =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), batches);
  auto work = [&](std::size_t t) {
    std::vector<const double*> ptr(batch);
    for (std::size_t b = t; b < batches; b += T) {
      const std::size_t first = b * batch, count = std::min(batch, n - first);
      for (std::size_t k = 0; k < count; ++k) ptr[k] = x[first + k].data();
      f(ptr.data(), count, &out[first]);
    }
  };
  if (T <= 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < T; ++t) pool.emplace_back(work, t);
  for (auto& th : pool) th.join();
}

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
    evaluate_batched(f, batch, s_.threads, x, fx);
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

}  // namespace axo::ident
