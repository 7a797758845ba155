#include "parallel_bench.hpp"

#include <bit>
#include <cstdio>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "bench_support.hpp"

namespace axo::bench {

using namespace axo::ident;

namespace {

/// One piece of work timed on 1 and on N threads; returns a digest of its result.
struct Work {
  std::string what;
  std::function<std::string(int threads)> run;
};

std::string digest(const std::vector<double>& values) {
  std::string s;
  for (double v : values) s += std::to_string(std::bit_cast<std::uint64_t>(v)) + ",";
  return s;
}

/// What one session and model are timed on. The closures keep references to `problem`, `obj`,
/// `fit` and `xs`, which outlive them.
std::vector<Work> session_works(const ReferenceMuscleObjective& problem,
                                const FastMuscleObjective& obj, const MuscleOptimizerAdaptor& fit,
                                const std::vector<std::vector<double>>& xs,
                                const std::string& model) {
  // The polish's Jacobian at the first candidate, with the polish's steps: one column per free
  // parameter (the delays held).
  const DifferenceColumns dc = difference_columns(fit, xs[0]);
  const std::size_t n = obj.fit_samples();
  return {{"CMA-ES generation (24 candidates)",
           [&fit, &xs](int t) {
             std::vector<Evaluation> out;
             fit.evaluate_population(xs, out, t);
             std::vector<double> v;
             for (const auto& e : out) v.push_back(e.objective);
             return digest(v);
           }},
          {"polish Jacobian (" + std::to_string(dc.columns.size()) + " columns)",
           [&fit, &xs, dc, r = std::vector<double>(n),
            J = std::vector<std::vector<double>>(dc.columns.size(), std::vector<double>(n))](
               int t) mutable {
             std::vector<double*> o;
             for (auto& c : J) o.push_back(c.data());
             fit.residuals_and_differences(xs[0].data(), dc.columns, dc.steps, r.data(), o, t);
             std::vector<double> v{r[r.size() / 2]};
             for (const auto& c : J) v.push_back(c[c.size() / 2]);
             return digest(v);
           }},
          {"default calibration (cmaes-lm)", [&problem, model](int t) {
             CalibrationRunSettings s = default_calibration_settings("cmaes-lm", model);
             s.threads = t;
             const CalibrationRun run = run_calibration(problem, s, {}, stop_flag());
             if (run.interrupted) throw Interrupted();
             return digest(run.starts[run.best].x);
           }}};
}

/// One work timed: whole calibrations `repeats` times each, alternating, the medians; the
/// short ones by seconds_per_call. Prints its row and returns it as JSON.
nlohmann::json time_work(const Work& w, const std::string& session, const std::string& model,
                         const ParallelBenchOptions& o) {
  std::string d1, dT;
  double t1 = 0, tT = 0;
  std::vector<double> runs1, runsT;
  if (w.what.rfind("default", 0) == 0) {
    bool same = true;
    for (int k = 0; k < o.repeats; ++k) {
      auto t0 = Clock::now();
      const std::string a = w.run(1);
      runs1.push_back(since(t0));
      t0 = Clock::now();
      const std::string b = w.run(o.threads);
      runsT.push_back(since(t0));
      if (k == 0) {
        d1 = a;
        dT = b;
      }
      same = same && a == d1 && b == dT;
    }
    if (!same) dT = "differs between repeats";
    t1 = median(runs1);
    tT = median(runsT);
  } else {
    t1 = seconds_per_call([&] { d1 = w.run(1); });
    tT = seconds_per_call([&] { dT = w.run(o.threads); });
  }
  const double speedup = t1 / tT;
  std::printf("%-26s %-34s %9.4gs %9.4gs %7.2fx %9.0f%% %s\n", (session + " / " + model).c_str(),
              w.what.c_str(), t1, tT, speedup, 100 * speedup / o.threads, d1 == dT ? "yes" : "NO");
  std::fflush(stdout);
  return {{"session", session},
          {"model", model},
          {"work", w.what},
          {"one_thread_s", t1},
          {"threads_s", tT},
          {"speedup", speedup},
          {"efficiency", speedup / o.threads},
          {"bit_identical", d1 == dT},
          {"one_thread_runs_s", runs1},
          {"threads_runs_s", runsT}};
}

/// 24 feasible candidates drawn uniformly within the bounds (seed 5).
std::vector<std::vector<double>> feasible_candidates(const ReferenceMuscleObjective& problem,
                                                     const FastMuscleObjective& obj) {
  RandomStream rng(5);
  std::vector<std::vector<double>> xs;
  while (xs.size() < 24) {
    std::vector<double> x(problem.dimension());
    for (std::size_t d = 0; d < x.size(); ++d)
      x[d] = rng.uniform(problem.lower()[d], problem.upper()[d]);
    if (obj.violation(x.data()) == 0) xs.push_back(x);
  }
  return xs;
}

}  // namespace

int parallel_bench(const ParallelBenchOptions& o) {
  install_interrupt_handlers("axo-bench");
  try {
    nlohmann::json report = {{"threads", o.threads},
                             {"repeats", o.repeats},
                             {"hardware_concurrency", std::thread::hardware_concurrency()},
                             {"cases", nlohmann::json::array()}};
    std::printf("%-26s %-34s %10s %10s %8s %10s %s\n", "session / model", "work", "1 thread",
                (std::to_string(o.threads) + " threads").c_str(), "speedup", "efficiency",
                "identical");
    const std::vector<std::pair<std::string, std::vector<SessionExerciseSpec>>> sessions = {
        {"bundled", bundled_wearer_exercises()}, {"thesis-protocol", thesis_protocol_exercises()}};
    for (const auto& [name, exercises] : sessions)
      for (const std::string model : {"2-muscle", "4-muscle"}) {
        runtime::MuscleRuntimeConfig truth = bundled_wearer_truth();
        if (model == "2-muscle") truth = two_muscle_truth(truth);
        const std::string manifest =
            bench_session(o.work, "parallel-" + name + "-" + model, truth, exercises, 1);
        const MuscleModelSetup setup = thesis_muscle_model(model);
        const CalibrationData data = load_calibration_data(manifest, setup);
        const ReferenceMuscleObjective problem(data);
        const FastMuscleObjective obj(data);
        const MuscleOptimizerAdaptor fit(obj, setup);
        const std::vector<std::vector<double>> xs = feasible_candidates(problem, obj);
        for (const Work& w : session_works(problem, obj, fit, xs, model))
          report["cases"].push_back(time_work(w, name, model, o));
      }
    if (!o.json_out.empty()) write_file_atomically(o.json_out, report.dump(2) + "\n");
  } catch (const Interrupted&) {
    std::fprintf(stderr, "axo-bench: interrupted; nothing written\n");
    return axo::cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-bench: " << e.what() << "\n";
    return axo::cli::kBadInput;
  }
  return axo::cli::kSuccess;
}

}  // namespace axo::bench
