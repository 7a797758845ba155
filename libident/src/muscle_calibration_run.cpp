#include "axo/ident/muscle_calibration_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "axo/ident/atomic_file.hpp"
#include "axo/ident/muscle_polish.hpp"
#include "axo/ident/random_stream.hpp"
#include "axo/models/pack.hpp"

namespace axo::ident {

const char* to_string(MuscleOptimizer o) {
  switch (o) {
    case MuscleOptimizer::pso:
      return "pso";
    case MuscleOptimizer::nlopt:
      return "nlopt";
    case MuscleOptimizer::pso_lm:
      return "pso-lm";
    case MuscleOptimizer::cmaes_lm:
      return "cmaes-lm";
  }
  return "?";
}

MuscleOptimizer parse_muscle_optimizer(const std::string& name) {
  if (name == "pso") return MuscleOptimizer::pso;
  if (name == "nlopt") return MuscleOptimizer::nlopt;
  if (name == "pso-lm") return MuscleOptimizer::pso_lm;
  if (name == "cmaes-lm") return MuscleOptimizer::cmaes_lm;
  throw std::invalid_argument("optimizer '" + name + "': expected cmaes-lm, pso-lm, pso or nlopt");
}

CalibrationRunSettings default_calibration_settings(MuscleOptimizer o, const std::string& model) {
  if (model != "2-muscle" && model != "4-muscle")
    throw std::invalid_argument("model '" + model + "': expected 2-muscle or 4-muscle");
  CalibrationRunSettings s;
  s.optimizer = o;
  s.starts = o == MuscleOptimizer::pso_lm || o == MuscleOptimizer::cmaes_lm ? 1 : 200;
  s.cmaes.population = 24;
  s.cmaes.initial_step = 0.5;
  // Measured (README, "Calibration speed"): 5000 evaluations bring the 2-muscle model to its
  // noise floor in about 4 s; the 4-muscle model needs more, 20000 fit inside 30 s.
  s.cmaes.max_evaluations = model == "2-muscle" ? 5000 : 20000;
  s.pso.generations = 500;
  s.polish_iterations = 100;
  return s;
}

std::string calibration_fingerprint(const CalibrationRunSettings& s, const CalibrationData& d) {
  nlohmann::json j = {{"optimizer", to_string(s.optimizer)},
                      {"polish_iterations", s.polish_iterations},
                      {"cmaes_population", s.cmaes.population},
                      {"cmaes_initial_step", s.cmaes.initial_step},
                      {"cmaes_evaluations", s.cmaes.max_evaluations},
                      {"seed", s.seed},
                      {"particles", s.pso.particles},
                      {"generations", s.pso.generations},
                      {"omega", s.pso.omega},
                      {"eta1", s.pso.eta1},
                      {"eta2", s.pso.eta2},
                      {"max_velocity", s.pso.max_velocity},
                      {"neighbours", s.pso.neighbours},
                      {"nlopt_evaluations", s.nlopt_evaluations},
                      {"model", d.setup.model},
                      {"emg_rate_hz", d.emg_rate_Hz},
                      {"lower", d.setup.lower},
                      {"upper", d.setup.upper}};
  for (const auto& e : d.exercises)
    j["exercises"].push_back({{"name", e.name}, {"fit", e.fit}, {"samples", e.torque_Nm.size()}});
  return models::sha256_hex(j.dump());
}

namespace {

StartResult run_pso(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                    const CalibrationRunSettings& s, int start) {
  PsoSettings ps = s.pso;
  ps.seed = derive_seed(s.seed, "start " + std::to_string(start));
  ps.threads = s.threads;
  const PsoResult r =
      ParticleSwarm(ps).minimize([&](const double* const* x, std::size_t count,
                                     Evaluation* out) { fast.evaluate(x, count, out); },
                                 kObjectiveLanes, p.lower(), p.upper(),
                                 [&](int, const Evaluation& best) {
                                   if (s.on_generation) s.on_generation(best.objective);
                                 });
  StartResult out{start, r.x, r.best, r.evaluations, r.best_per_generation, {}};
  for (std::size_t g = 0; g < r.best_per_generation.size(); ++g)
    out.convergence_evaluations.push_back(static_cast<double>(ps.particles) *
                                          static_cast<double>(g + 2));
  return out;
}

StartResult run_cmaes(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                      const CalibrationRunSettings& s, int start) {
  CmaEsSettings cs = s.cmaes;
  std::vector<double> spent;
  cs.seed = derive_seed(s.seed, "start " + std::to_string(start));
  cs.threads = s.threads;
  const CmaEsResult r = CmaEs(cs).minimize([&](const double* const* x, std::size_t count,
                                               Evaluation* out) { fast.evaluate(x, count, out); },
                                           kObjectiveLanes, p.lower(), p.upper(),
                                           [&](long evaluations, const Evaluation& best) {
                                             spent.push_back(static_cast<double>(evaluations));
                                             if (s.on_generation) s.on_generation(best.objective);
                                           });
  return {start, r.x, r.best, r.evaluations, r.best_per_generation, spent};
}

StartResult polish_start(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                         const CalibrationRunSettings& s, StartResult r);

StartResult run_pso_lm(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                       const CalibrationRunSettings& s, int start) {
  return polish_start(p, fast, s, run_pso(p, fast, s, start));
}

StartResult run_cmaes_lm(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                         const CalibrationRunSettings& s, int start) {
  return polish_start(p, fast, s, run_cmaes(p, fast, s, start));
}

StartResult polish_start(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                         const CalibrationRunSettings& s, StartResult r) {
  if (r.best.violation > 0) return r;  // nothing feasible to polish
  PolishSettings ps;
  ps.max_iterations = s.polish_iterations;
  ps.threads = s.threads;
  const PolishResult pr = polish_muscle_fit(fast, p.data().setup, r.x, ps);
  if (better(pr.best, r.best)) {
    r.x = pr.x;
    r.best = pr.best;
  }
  const double jacobian =
      static_cast<double>(fast.dimension() - fast.muscles() + 1);  // about one per iteration
  for (std::size_t k = 0; k < pr.history.size(); ++k)
    r.convergence_evaluations.push_back(static_cast<double>(r.evaluations) +
                                        jacobian * static_cast<double>(k + 1));
  r.evaluations += pr.evaluations;
  r.convergence.insert(r.convergence.end(), pr.history.begin(), pr.history.end());
  return r;
}

struct NloptData {
  const MuscleCalibrationProblem* p{nullptr};
  long evaluations{0};
  double best{INFINITY};
  std::vector<double> history;
};

double nlopt_objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* d = static_cast<NloptData*>(data);
  ++d->evaluations;
  // COBYLA handles the pole rule as a constraint; a muscle with L_max <= L_CE0 + L_ts cannot be
  // simulated, so that point gets a large value instead.
  double lengths = 0;
  for (std::size_t m = 0; m * 13 < x.size(); ++m)
    lengths += std::max(0.0, x[13 * m + 5] + x[13 * m + 6] - x[13 * m + 4]);
  if (lengths > 0) return 1e12 * (1 + lengths);
  double se = 0;
  std::size_t n = 0;
  for (const auto& e : d->p->data().exercises) {
    if (!e.fit) continue;
    const auto tau = d->p->torque(x, e);
    for (std::size_t k = 0; k < tau.size(); ++k)
      se += (tau[k] - e.torque_Nm[k]) * (tau[k] - e.torque_Nm[k]);
    n += tau.size();
  }
  const double f = se / static_cast<double>(n);
  if (f < d->best) d->best = f;
  if (d->evaluations % 50 == 0) d->history.push_back(d->best);
  return f;
}

double nlopt_constraint(const std::vector<double>& x, std::vector<double>&, void*) {
  double v = 0;
  for (std::size_t m = 0; m * 13 < x.size(); ++m)
    v += muscle_constraint_violation(x[13 * m], x[13 * m + 1], x[13 * m + 4], x[13 * m + 5],
                                     x[13 * m + 6]);
  return v;
}

StartResult run_nlopt(const MuscleCalibrationProblem& p, const CalibrationRunSettings& s,
                      int start) {
  RandomStream rng(derive_seed(s.seed, "start " + std::to_string(start)));
  const auto lo = p.lower(), hi = p.upper();
  std::vector<double> x(lo.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(lo[k], hi[k]);
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  NloptData data;
  data.p = &p;
  opt.set_min_objective(nlopt_objective, &data);
  opt.add_inequality_constraint(nlopt_constraint, nullptr, 1e-9);
  opt.set_maxeval(s.nlopt_evaluations);
  opt.set_xtol_rel(1e-6);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  }
  StartResult r{start, x, p(x), data.evaluations, data.history, {}};
  return r;
}

nlohmann::json to_json(const StartResult& r) {
  return {{"start", r.start},
          {"x", r.x},
          {"objective", r.best.objective},
          {"violation", r.best.violation},
          {"evaluations", r.evaluations},
          {"convergence", r.convergence},
          {"convergence_evaluations", r.convergence_evaluations}};
}

/// JSON has no infinity: nlohmann writes it as null (e.g. the best of a generation with no
/// feasible point), and null reads back as infinity.
std::vector<double> numbers_or_inf(const nlohmann::json& a) {
  std::vector<double> v;
  for (const auto& e : a) v.push_back(e.is_null() ? INFINITY : e.get<double>());
  return v;
}

StartResult from_json(const nlohmann::json& j) {
  StartResult r;
  r.start = j["start"];
  r.x = j["x"].get<std::vector<double>>();
  r.best = {j["objective"].is_null() ? INFINITY : j["objective"].get<double>(), j["violation"]};
  r.evaluations = j["evaluations"];
  r.convergence = numbers_or_inf(j["convergence"]);
  if (j.contains("convergence_evaluations"))
    r.convergence_evaluations = numbers_or_inf(j["convergence_evaluations"]);
  return r;
}

}  // namespace

CalibrationRun run_calibration(const MuscleCalibrationProblem& p, const CalibrationRunSettings& s,
                               const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& progress) {
  CalibrationRun run;
  const std::string fp = calibration_fingerprint(s, p.data());
  const MuscleObjective fast(p.data());
  if (!s.checkpoint.empty() && std::filesystem::exists(s.checkpoint)) {
    std::ifstream in(s.checkpoint);
    nlohmann::json c;
    try {
      in >> c;
    } catch (const std::exception&) {
      throw std::runtime_error(s.checkpoint +
                               ": not a readable checkpoint (delete it to start over)");
    }
    if (c.value("fingerprint", "") != fp)
      throw std::runtime_error(s.checkpoint +
                               ": checkpoint of a different calibration (other data or settings); "
                               "delete it or choose another --checkpoint");
    for (const auto& r : c["starts"]) run.starts.push_back(from_json(r));
    run.resumed_from = static_cast<int>(run.starts.size());
  }
  const auto t0 = std::chrono::steady_clock::now();
  long evals = 0;
  for (int k = static_cast<int>(run.starts.size()); k < s.starts; ++k) {
    if (stop) {
      run.interrupted = true;
      break;
    }
    switch (s.optimizer) {
      case MuscleOptimizer::pso:
        run.starts.push_back(run_pso(p, fast, s, k));
        break;
      case MuscleOptimizer::pso_lm:
        run.starts.push_back(run_pso_lm(p, fast, s, k));
        break;
      case MuscleOptimizer::cmaes_lm:
        run.starts.push_back(run_cmaes_lm(p, fast, s, k));
        break;
      case MuscleOptimizer::nlopt:
        run.starts.push_back(run_nlopt(p, s, k));
        break;
    }
    evals += run.starts.back().evaluations;
    {
      std::size_t b = 0;
      for (std::size_t i = 1; i < run.starts.size(); ++i)
        if (better(run.starts[i].best, run.starts[b].best)) b = i;
      run.finished_at_s.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      run.best_after.push_back(run.starts[b].best.objective);
    }
    if (!s.checkpoint.empty()) {
      nlohmann::json c = {{"format", "axo-calibration-checkpoint"},
                          {"version", 1},
                          {"fingerprint", fp},
                          {"starts", nlohmann::json::array()}};
      for (const auto& r : run.starts) c["starts"].push_back(to_json(r));
      write_file_atomically(s.checkpoint, c.dump() + "\n");
    }
    if (progress) {
      std::size_t b = 0;
      for (std::size_t i = 1; i < run.starts.size(); ++i)
        if (better(run.starts[i].best, run.starts[b].best)) b = i;
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char line[200];
      std::snprintf(line, sizeof line,
                    "start %d/%d done, best objective %.5g N^2 m^2, %.0f evaluations/s", k + 1,
                    s.starts, run.starts[b].best.objective,
                    secs > 0 ? static_cast<double>(evals) / secs : 0.0);
      progress(line);
    }
  }
  for (std::size_t i = 1; i < run.starts.size(); ++i)
    if (better(run.starts[i].best, run.starts[run.best].best)) run.best = i;
  return run;
}

}  // namespace axo::ident
