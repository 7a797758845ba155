#include "axo/ident/muscle/muscle_calibration_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_infinity.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/muscle/muscle_polish.hpp"
#include "axo/ident/optim/random_stream.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/models/pack/pack_checksum.hpp"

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

nlohmann::json calibration_identity(const CalibrationRunSettings& s, const std::string& model,
                                    bool thesis_emg_mode, const nlohmann::json& configuration,
                                    const nlohmann::json& input_records) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& r : input_records) inputs[r.at("path").get<std::string>()] = r.at("sha256");
  return {{"tool_version", AXO_VERSION},
          {"model", model},
          {"emg_mode", thesis_emg_mode ? "thesis" : "causal"},
          {"configuration", configuration},
          {"optimizer",
           {{"name", to_string(s.optimizer)},
            {"starts", s.starts},
            {"seed", s.seed},
            {"polish_iterations", s.polish_iterations},
            {"cmaes_population", s.cmaes.population},
            {"cmaes_initial_step", s.cmaes.initial_step},
            {"cmaes_evaluations", s.cmaes.max_evaluations},
            {"particles", s.pso.particles},
            {"generations", s.pso.generations},
            {"omega", s.pso.omega},
            {"eta1", s.pso.eta1},
            {"eta2", s.pso.eta2},
            {"max_velocity", s.pso.max_velocity},
            {"neighbours", s.pso.neighbours},
            {"nlopt_evaluations", s.nlopt_evaluations}}},
          {"inputs", inputs}};
}

std::vector<std::string> identity_differences(const nlohmann::json& before,
                                              const nlohmann::json& now) {
  std::vector<std::string> out;
  auto get = [](const nlohmann::json& j, const char* k) {
    return j.is_object() && j.contains(k) ? j[k] : nlohmann::json();
  };
  const auto in0 = get(before, "inputs"), in1 = get(now, "inputs");
  if (in1.is_object())
    for (const auto& [path, sha] : in1.items()) {
      if (!in0.is_object() || !in0.contains(path))
        out.push_back("input file " + path + " was not an input of the checkpointed run");
      else if (in0[path] != sha)
        out.push_back("input file " + path + " changed since the checkpoint (its SHA-256 differs)");
    }
  if (in0.is_object())
    for (const auto& [path, sha] : in0.items())
      if (!in1.is_object() || !in1.contains(path))
        out.push_back("input file " + path + " of the checkpointed run is not an input now");
  for (const char* k : {"tool_version", "model", "emg_mode"})
    if (get(before, k) != get(now, k))
      out.push_back(std::string(k == std::string("tool_version") ? "the tool's version"
                                : k == std::string("model")      ? "--model"
                                                                 : "--emg-mode") +
                    ": " + get(before, k).dump() + " in the checkpoint, " + get(now, k).dump() +
                    " now");
  const auto o0 = get(before, "optimizer"), o1 = get(now, "optimizer");
  if (o0 != o1) {
    if (!o0.is_object() || !o1.is_object()) {
      out.push_back("the optimizer settings differ");
    } else {
      for (const auto& [k, v] : o1.items())
        if (!o0.contains(k) || o0[k] != v)
          out.push_back("optimizer setting '" + k +
                        "': " + (o0.contains(k) ? o0[k].dump() : std::string("absent")) +
                        " in the checkpoint, " + v.dump() + " now");
    }
  }
  const auto c0 = get(before, "configuration"), c1 = get(now, "configuration");
  if (c0 != c1) {
    std::string where;
    for (const auto& op : nlohmann::json::diff(c0, c1)) {
      if (!where.empty()) where += ", ";
      where += op.value("path", "");
    }
    out.push_back("the configuration (configs/fit-muscle.json merged with --config) differs at " +
                  (where.empty() ? std::string("its top level") : where));
  }
  return out;
}

namespace {

/// What one start needs besides the problem: the stop flag and where its progress goes.
struct StartContext {
  const std::atomic<bool>& stop;
  ProgressMode mode;
  std::string label;  ///< "start 1/1"
};

std::string objective_text(const Evaluation& best) {
  char b[96];
  if (best.violation > 0)
    std::snprintf(b, sizeof b, "no feasible point yet (violation %.3g)", best.violation);
  else
    std::snprintf(b, sizeof b, "best objective %.5g N^2 m^2", best.objective);
  return b;
}

StartResult run_pso(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                    const CalibrationRunSettings& s, int start, const StartContext& c) {
  PsoSettings ps = s.pso;
  ps.seed = derive_seed(s.seed, "start " + std::to_string(start));
  ps.threads = s.threads;
  ProgressMeter meter(c.label + ", PSO", ps.generations, "generations", c.mode);
  const PsoResult r =
      ParticleSwarm(ps).minimize([&](const double* const* x, std::size_t count,
                                     Evaluation* out) { fast.evaluate(x, count, out); },
                                 kObjectiveLanes, p.lower(), p.upper(),
                                 [&](int gen, const Evaluation& best) {
                                   if (s.on_generation) s.on_generation(best.objective);
                                   meter.update(gen + 1, objective_text(best));
                                   if (c.stop) throw Interrupted();
                                 });
  StartResult out{start, r.x, r.best, r.evaluations, r.best_per_generation, {}};
  for (std::size_t g = 0; g < r.best_per_generation.size(); ++g)
    out.convergence_evaluations.push_back(static_cast<double>(ps.particles) *
                                          static_cast<double>(g + 2));
  return out;
}

/// A CMA-ES phase: finished (`result`), or interrupted between two generations (`partial`: the
/// strategy's state and the evaluations spent after each generation so far, to continue from).
struct CmaEsPhase {
  StartResult result;
  bool interrupted{false};
  nlohmann::json partial;
};

CmaEsPhase run_cmaes(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                     const CalibrationRunSettings& s, int start, const StartContext& c,
                     const nlohmann::json* resume) {
  CmaEsSettings cs = s.cmaes;
  ProgressMeter meter(c.label + ", CMA-ES", static_cast<double>(cs.max_evaluations), "evaluations",
                      c.mode);
  std::vector<double> spent;
  if (resume) spent = resume->at("spent").get<std::vector<double>>();
  cs.seed = derive_seed(s.seed, "start " + std::to_string(start));
  cs.threads = s.threads;
  CmaEsControl control{&c.stop, resume ? &resume->at("state") : nullptr};
  const CmaEsResult r = CmaEs(cs).minimize(
      [&](const double* const* x, std::size_t count, Evaluation* out) {
        fast.evaluate(x, count, out);
      },
      kObjectiveLanes, p.lower(), p.upper(),
      [&](long evaluations, const Evaluation& best) {
        spent.push_back(static_cast<double>(evaluations));
        if (s.on_generation) s.on_generation(best.objective);
        meter.update(static_cast<double>(evaluations),
                     "generation " + std::to_string(spent.size()) + ", " + objective_text(best));
      },
      control);
  CmaEsPhase out;
  out.result = {start, r.x, r.best, r.evaluations, r.best_per_generation, spent};
  out.interrupted = r.interrupted;
  if (r.interrupted)
    out.partial = {{"start", start}, {"phase", "cmaes"}, {"state", r.state}, {"spent", spent}};
  return out;
}

StartResult polish_start(const MuscleCalibrationProblem& p, const MuscleObjective& fast,
                         const CalibrationRunSettings& s, StartResult r, const StartContext& c) {
  if (r.best.violation > 0) return r;  // nothing feasible to polish
  PolishSettings ps;
  ps.max_iterations = s.polish_iterations;
  ps.threads = s.threads;
  ps.stop = &c.stop;
  ProgressMeter meter(c.label + ", LM polish", s.polish_iterations, "iterations", c.mode);
  ps.on_iteration = [&](int iteration, double mse) {
    char b[64];
    std::snprintf(b, sizeof b, "fit MSE %.5g N^2 m^2", mse);
    meter.update(iteration, b);
  };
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
  const StartContext* c{nullptr};
  ProgressMeter* meter{nullptr};
  long evaluations{0};
  double best{INFINITY};
  std::vector<double> history;
};

double nlopt_objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* d = static_cast<NloptData*>(data);
  if (d->c->stop) throw nlopt::forced_stop();
  ++d->evaluations;
  // COBYLA handles the pole rule as a constraint; a muscle with L_max <= L_CE0 + L_ts cannot be
  // simulated, so that point gets a large value instead.
  using models::HillParameter;
  double lengths = 0;
  for (std::size_t m = 0; m * models::kHillParameterCount < x.size(); ++m) {
    const double* p = &x[models::hill_index(m, HillParameter::C1)];
    lengths += std::max(0.0, models::hill_value(p, HillParameter::L_CE0) +
                                 models::hill_value(p, HillParameter::L_ts) -
                                 models::hill_value(p, HillParameter::L_max));
  }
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
  if (d->evaluations % 50 == 0) {
    d->history.push_back(d->best);
    char b[64];
    std::snprintf(b, sizeof b, "best objective %.5g N^2 m^2", d->best);
    d->meter->update(static_cast<double>(d->evaluations), b);
  }
  return f;
}

double nlopt_constraint(const std::vector<double>& x, std::vector<double>&, void*) {
  double v = 0;
  for (std::size_t m = 0; m * models::kHillParameterCount < x.size(); ++m)
    v += muscle_constraint_violation(&x[models::hill_index(m, models::HillParameter::C1)]);
  return v;
}

StartResult run_nlopt(const MuscleCalibrationProblem& p, const CalibrationRunSettings& s, int start,
                      const StartContext& c) {
  RandomStream rng(derive_seed(s.seed, "start " + std::to_string(start)));
  const auto lo = p.lower(), hi = p.upper();
  std::vector<double> x(lo.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = rng.uniform(lo[k], hi[k]);
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  ProgressMeter meter(c.label + ", NLopt COBYLA", s.nlopt_evaluations, "evaluations", c.mode);
  NloptData data;
  data.p = &p;
  data.c = &c;
  data.meter = &meter;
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
  if (c.stop) throw Interrupted();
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

StartResult from_json(const nlohmann::json& j) {
  StartResult r;
  r.start = j["start"];
  r.x = j["x"].get<std::vector<double>>();
  r.best = {number_or_infinity(j["objective"]), j["violation"]};
  r.evaluations = j["evaluations"];
  r.convergence = numbers_or_infinity(j["convergence"]);
  if (j.contains("convergence_evaluations"))
    r.convergence_evaluations = numbers_or_infinity(j["convergence_evaluations"]);
  return r;
}

}  // namespace

CalibrationCheckpoint read_calibration_checkpoint(const std::string& path,
                                                  const nlohmann::json& identity) {
  CalibrationCheckpoint out{path, identity, {}, nullptr};
  if (path.empty() || !std::filesystem::exists(path)) return out;
  const auto damaged = [&](const std::string& why) {
    return InputError(path, 0,
                      "not a readable calibration checkpoint (" + why +
                          "); run with --restart to discard it and start afresh");
  };
  nlohmann::json c;
  try {
    c = nlohmann::json::parse(read_text_file(path));
  } catch (const std::exception& e) {
    throw damaged(e.what());
  }
  if (!c.is_object() || c.value("format", "") != "axo-calibration-checkpoint")
    throw damaged("field 'format': expected \"axo-calibration-checkpoint\"");
  if (c.value("version", 0) != 2)
    throw InputError(path, 0,
                     "a checkpoint of an older axo-fit-muscle (it does not record what its "
                     "result depends on); run with --restart to discard it and start afresh");
  const auto changes = identity_differences(c.value("identity", nlohmann::json()), identity);
  if (!changes.empty()) {
    std::string text;
    for (const auto& ch : changes) text += "\n  - " + ch;
    throw InputError(
        path, 0,
        "this checkpoint belongs to a different calibration and is not used; what changed:" + text +
            "\nrun with --restart to discard it and start afresh, or choose "
            "another --checkpoint");
  }
  try {
    for (const auto& r : c.at("starts")) out.finished.push_back(from_json(r));
    if (c.contains("partial")) {
      const nlohmann::json& part = c["partial"];
      const std::string phase = part.at("phase");
      (void)part.at("start").get<int>();
      if (phase == "polish")
        (void)from_json(part.at("result"));
      else if (phase != "cmaes" || !part.at("state").is_object() || !part.at("spent").is_array())
        throw damaged("field 'partial': not a start under way");
      out.partial = part;
    }
  } catch (const nlohmann::json::exception& e) {
    throw damaged(e.what());
  }
  return out;
}

namespace {

void write_checkpoint(const CalibrationCheckpoint& checkpoint,
                      const std::vector<StartResult>& starts, const nlohmann::json& partial) {
  if (checkpoint.path.empty()) return;
  nlohmann::json c = {{"format", "axo-calibration-checkpoint"},
                      {"version", 2},
                      {"identity", checkpoint.identity},
                      {"starts", nlohmann::json::array()}};
  for (const auto& r : starts) c["starts"].push_back(to_json(r));
  if (!partial.is_null()) c["partial"] = partial;
  write_file_atomically(checkpoint.path, c.dump() + "\n");
}

std::string partial_text(const nlohmann::json& partial) {
  if (partial.is_null()) return "";
  const int start = partial.at("start");
  if (partial.at("phase") == "polish")
    return "start " + std::to_string(start + 1) + " at its LM polish";
  return "start " + std::to_string(start + 1) + " at CMA-ES evaluation " +
         std::to_string(partial.at("state").at("evaluations").get<long>());
}

}  // namespace

std::string checkpoint_summary(const CalibrationCheckpoint& c) {
  std::string out;
  if (!c.finished.empty())
    out =
        std::to_string(c.finished.size()) + " finished start" + (c.finished.size() == 1 ? "" : "s");
  if (c.partial.is_object()) out += (out.empty() ? "" : " and ") + partial_text(c.partial);
  return out;
}

CalibrationRun run_calibration(const MuscleCalibrationProblem& p, const CalibrationRunSettings& s,
                               const CalibrationCheckpoint& checkpoint,
                               const std::atomic<bool>& stop, ProgressMode progress) {
  CalibrationRun run;
  const MuscleObjective fast(p.data());
  run.starts = checkpoint.finished;
  if (static_cast<int>(run.starts.size()) > s.starts) run.starts.resize(s.starts);
  run.resumed_from = static_cast<int>(run.starts.size());
  // The start under way when the checkpoint was written, if it is the next one.
  nlohmann::json partial;
  if (checkpoint.partial.is_object() &&
      checkpoint.partial.value("start", -1) == static_cast<int>(run.starts.size()) &&
      s.optimizer != MuscleOptimizer::pso && s.optimizer != MuscleOptimizer::nlopt) {
    partial = checkpoint.partial;
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = static_cast<int>(run.starts.size()); k < s.starts; ++k) {
    if (stop) {
      run.interrupted = true;
      write_checkpoint(checkpoint, run.starts, partial);  // what was read is kept as it was
      break;
    }
    const StartContext c{stop, progress,
                         "start " + std::to_string(k + 1) + "/" + std::to_string(s.starts)};
    // pso-lm and cmaes-lm: a search, then the polish; an interrupted CMA-ES keeps its state, an
    // interrupted polish the search's result, so the rerun continues where this one stopped.
    nlohmann::json now;  // the partial start to save if this one is interrupted
    try {
      switch (s.optimizer) {
        case MuscleOptimizer::pso:
          run.starts.push_back(run_pso(p, fast, s, k, c));
          break;
        case MuscleOptimizer::nlopt:
          run.starts.push_back(run_nlopt(p, s, k, c));
          break;
        case MuscleOptimizer::pso_lm:
        case MuscleOptimizer::cmaes_lm: {
          StartResult searched;
          if (!partial.is_null() && partial.at("phase") == "polish") {
            searched = from_json(partial.at("result"));
          } else if (s.optimizer == MuscleOptimizer::pso_lm) {
            searched = run_pso(p, fast, s, k, c);
          } else {
            const bool cont = !partial.is_null() && partial.at("phase") == "cmaes";
            CmaEsPhase phase = run_cmaes(p, fast, s, k, c, cont ? &partial : nullptr);
            if (phase.interrupted) {
              now = phase.partial;
              throw Interrupted();
            }
            searched = std::move(phase.result);
          }
          now = {{"start", k}, {"phase", "polish"}, {"result", to_json(searched)}};
          run.starts.push_back(polish_start(p, fast, s, std::move(searched), c));
          break;
        }
      }
      partial = nullptr;
    } catch (const Interrupted&) {
      run.interrupted = true;  // the finished starts are kept, and where this one stood
      write_checkpoint(checkpoint, run.starts, now);
      run.interrupted_partial = partial_text(now);
      break;
    }
    {
      std::size_t b = 0;
      for (std::size_t i = 1; i < run.starts.size(); ++i)
        if (better(run.starts[i].best, run.starts[b].best)) b = i;
      run.finished_at_s.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      run.best_after.push_back(run.starts[b].best.objective);
      if (progress != ProgressMode::quiet && s.starts > 1)
        std::fprintf(stderr, "start %d/%d done; best so far: %s\n", k + 1, s.starts,
                     objective_text(run.starts[b].best).c_str());
    }
    write_checkpoint(checkpoint, run.starts, nullptr);
  }
  for (std::size_t i = 1; i < run.starts.size(); ++i)
    if (better(run.starts[i].best, run.starts[run.best].best)) run.best = i;
  return run;
}

}  // namespace axo::ident
