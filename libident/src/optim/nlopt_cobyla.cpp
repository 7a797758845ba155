#include "axo/ident/optim/nlopt_cobyla.hpp"

#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"

namespace axo::ident {

NloptCobyla::NloptCobyla(long evaluations) : evaluations_(evaluations) {
  if (evaluations < 1)
    throw std::invalid_argument("NloptCobyla: evaluations must be at least 1, got " +
                                std::to_string(evaluations));
}

namespace {

struct Context {
  const Problem* problem;
  const OptimizerRun* run;
  long evaluations{0};
  Evaluation best{INFINITY, INFINITY};
  std::vector<double> history, at;
};

double objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* c = static_cast<Context*>(data);
  if (c->run->stop && c->run->stop->load()) throw nlopt::forced_stop();
  ++c->evaluations;
  Evaluation e;
  const double* p = x.data();
  c->problem->evaluate(&p, 1, &e);
  if (better(e, c->best)) c->best = e;
  if (c->evaluations % 50 == 0) {
    c->history.push_back(c->best.objective);
    c->at.push_back(static_cast<double>(c->evaluations));
    if (c->run->on_progress) c->run->on_progress(static_cast<double>(c->evaluations), c->best, "");
  }
  return std::isfinite(e.objective) ? e.objective : 1e12 * (1 + e.violation);
}

double constraint(const std::vector<double>& x, std::vector<double>&, void* data) {
  return static_cast<Context*>(data)->problem->violation(x.data());
}

}  // namespace

OptimizerResult NloptCobyla::minimize(const Problem& problem, const OptimizerRun& run) const {
  RandomStream rng(run.seed);
  const auto lo = problem.lower(), hi = problem.upper();
  std::vector<double> x(lo.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(lo[k], hi[k]);
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  Context c{&problem, &run, 0, {INFINITY, INFINITY}, {}, {}};
  opt.set_min_objective(objective, &c);
  opt.add_inequality_constraint(constraint, &c, 1e-9);
  opt.set_maxeval(static_cast<int>(std::min<long>(evaluations_, 1'000'000'000)));
  opt.set_xtol_rel(1e-6);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  }
  OptimizerResult out;
  if (run.stop && run.stop->load()) {
    out.interrupted = true;
    return out;
  }
  out.x = x;
  const double* p = out.x.data();
  problem.evaluate(&p, 1, &out.best);
  out.evaluations = c.evaluations;
  out.convergence = c.history;
  out.convergence_evaluations = c.at;
  return out;
}

}  // namespace axo::ident
