#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/json_infinity.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "muscle/calibration_internals.hpp"

namespace axo::ident::detail {

EarlyProblem early_problem(const CalibrationData& full, const FastMuscleObjective& whole,
                           const OptimizerSequence& algorithms) {
  std::size_t samples = 0, min_exercise = 0;
  bool project = false;
  for (const auto& a : algorithms)
    if (a->early_fit_samples() > 0) {
      samples = a->early_fit_samples();
      min_exercise = a->early_min_record_samples();
      project = a->early_projects_linear_parameters();
    }
  EarlyProblem e;
  // A projected search needs its own problem even on data no larger than the early cut.
  if (samples == 0 || (whole.fit_samples() <= samples && !project)) return e;
  e.data = std::make_unique<CalibrationData>(early_calibration_data(full, samples, min_exercise));
  e.objective = std::make_unique<FastMuscleObjective>(*e.data);
  e.problem = std::make_unique<MuscleOptimizerAdaptor>(
      *e.objective, e.data->setup, project ? ForceHandling::projected : ForceHandling::as_given);
  return e;
}

std::string objective_text(const Evaluation& best) {
  char b[96];
  if (best.violation > 0)
    std::snprintf(b, sizeof b, "no feasible point yet (violation %.3g)", best.violation);
  else
    std::snprintf(b, sizeof b, "best objective %.5g N^2 m^2", best.objective);
  return b;
}

namespace {

/// One algorithm's result folded into the start's: the better point, the convergence appended.
void accumulate(const OptimizerResult& r, StartResult& acc) {
  if (better(r.best, acc.best)) {
    acc.x = r.x;
    acc.best = r.best;
  }
  for (double e : r.convergence_evaluations)
    acc.convergence_evaluations.push_back(static_cast<double>(acc.evaluations) + e);
  acc.evaluations += r.evaluations;
  acc.convergence.insert(acc.convergence.end(), r.convergence.begin(), r.convergence.end());
}

/// One algorithm of the start: from the start's best so far (`have`), resumed from its state
/// when the checkpoint stopped in it, its progress on the meter; an algorithm that searches on
/// the early objective has its result rescored on the whole.
OptimizerResult run_algorithm(const MuscleOptimizerAdaptor& problem,
                              const CalibrationRunSettings& s, const Optimizer& algorithm,
                              std::size_t a, int start, const StartContext& c,
                              const StartPartial* resume, const StartResult& acc, bool have) {
  ProgressMeter meter(c.label + ", " + algorithm.label(), algorithm.budget(),
                      algorithm.budget_unit(), c.mode);
  const bool early = c.early && algorithm.early_fit_samples() > 0;
  OptimizerRun run;
  run.seed = derive_seed(s.seed, "start " + std::to_string(start));
  run.threads = s.threads;
  run.stop = &c.stop;
  run.start = have ? &acc.x : nullptr;
  run.resume =
      resume && a == resume->algorithm && !resume->state.is_null() ? &resume->state : nullptr;
  run.candidates = acc.candidates.empty() ? nullptr : &acc.candidates;
  // Time-to-precision figures (axo-bench) need the whole objective: during an early search its
  // best point is rescored on all the samples twice a second (not part of the result).
  auto last_rescore = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  if (early && s.on_generation)
    run.on_best_point = [&](const std::vector<double>& x) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_rescore < std::chrono::milliseconds(500)) return;
      last_rescore = now;
      std::vector<double> point = x;
      c.early->complete(point);
      const double* p = point.data();
      Evaluation full;
      problem.evaluate(&p, 1, &full);
      s.on_generation(full.objective);
    };
  run.screen = c.early;
  run.on_budget = [&](double budget) { meter.set_budget(budget); };
  run.on_progress = [&](double done, const Evaluation& best, const std::string& status) {
    if (s.on_generation && !early) s.on_generation(best.objective);
    meter.update(done,
                 (status.empty() ? "" : status + ", ") + (early ? "early objective, " : "") +
                     objective_text(best),
                 best.objective);
  };
  OptimizerResult r =
      algorithm.minimize(early ? static_cast<const Problem&>(*c.early) : problem, run);
  if (early && !r.interrupted && !r.x.empty()) {
    // A projected early objective chose the forces: the points stand for those.
    c.early->complete(r.x);
    for (auto& candidate : r.candidates) c.early->complete(candidate);
    const double* p = r.x.data();
    problem.evaluate(&p, 1, &r.best);
    if (s.on_generation) s.on_generation(r.best.objective);
  }
  return r;
}

}  // namespace

StartResult run_start(const MuscleOptimizerAdaptor& problem, const CalibrationRunSettings& s,
                      const OptimizerSequence& algorithms, int start, const StartContext& c,
                      const StartPartial* resume, std::optional<StartPartial>& stopped) {
  StartResult acc{start, {}, {}, 0, {}, {}, {}};
  bool have = false;
  std::size_t first = 0;
  if (resume) {
    first = resume->algorithm;
    if (!resume->result.is_null()) {
      acc = from_json(resume->result);
      have = true;
    }
  }
  for (std::size_t a = first; a < algorithms.size(); ++a) {
    if (have && acc.best.violation > 0) break;  // nothing feasible for a local method to polish
    OptimizerResult r = run_algorithm(problem, s, *algorithms[a], a, start, c, resume, acc, have);
    if (r.interrupted) {
      stopped = StartPartial{start, a, r.state, have ? to_json(acc) : nlohmann::json()};
      return acc;
    }
    if (!have) {
      acc = {start,       r.x, r.best, r.evaluations, r.convergence, r.convergence_evaluations,
             r.candidates};
      have = true;
      continue;
    }
    accumulate(r, acc);
  }
  acc.candidates.clear();  // the start is finished: only the polish needed them
  return acc;
}

}  // namespace axo::ident::detail
