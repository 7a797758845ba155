// axo-bench calibration: our default muscle calibration against PaGMO's PSO (the thesis's
// settings) and CMA-ES on exactly our objective, plus the kernel's cost per (sample x muscle).
// A benchmark, not a test: it prints figures and writes them as JSON.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/parameter_estimate.hpp"
#include "axo/ident/muscle/kincom_zero_readings.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_fit_problem.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/muscle/muscle_prior.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "axo/ident/optim/random_stream.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/synth/held_out_wearers.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/models/nmse.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "cli_conventions.hpp"

#ifdef AXO_HAVE_PAGMO
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

using namespace axo;
using namespace axo::ident;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Case {
  std::string label, manifest, model;
  std::optional<runtime::MuscleRuntimeConfig> truth;
  std::string wearer;        ///< the person (a prior never comes from the same one)
  std::string protocol;      ///< "bench" (1 + 1 fit exercises) or "thesis" (3 + 3)
  bool held_out{false};      ///< not looked at while the defaults were designed
  std::string implausible;   ///< a held-out draw that is not a person: why (reported, no target)
  double force_noise_Nm2{};  ///< (sigma_F l)^2: the floor of the force noise alone
};

/// The mark after a case's rows: held out, and implausible (then not one of the targets).
std::string case_mark(const Case& c) {
  if (!c.held_out) return "";
  return c.implausible.empty() ? "  (held out)" : "  (held out; implausible, not a target)";
}

double validation_nmse(const MuscleObjective& obj, const CalibrationData& data,
                       const std::vector<double>& x) {
  if (obj.violation(x.data()) > 0) return NAN;
  std::vector<std::vector<double>> model;
  std::vector<std::span<const double>> ms, hs;
  for (std::size_t e = 0; e < data.exercises.size(); ++e)
    if (!data.exercises[e].fit) model.push_back(obj.torque(x, e));
  std::size_t k = 0;
  for (const auto& e : data.exercises) {
    if (e.fit) continue;
    ms.emplace_back(e.torque_Nm);
    hs.emplace_back(model[k++]);
  }
  return ms.empty() ? NAN : models::nmse_fitness_pooled(ms, hs);
}

/// Nanoseconds per (grid sample x muscle) of one batched evaluation on one core.
double kernel_cost(const MuscleObjective& obj, const MuscleCalibrationProblem& p,
                   std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<std::vector<double>> xs;
  while (xs.size() < kObjectiveLanes) {
    std::vector<double> x(p.dimension());
    for (std::size_t d = 0; d < x.size(); ++d) x[d] = rng.uniform(p.lower()[d], p.upper()[d]);
    if (obj.violation(x.data()) == 0) xs.push_back(x);
  }
  std::vector<const double*> ptr;
  for (const auto& x : xs) ptr.push_back(x.data());
  std::size_t grid = 0;
  for (const auto& e : obj.exercises())
    if (e.fit) grid += e.samples;
  Evaluation out[kObjectiveLanes];
  int reps = 0;
  const auto t0 = Clock::now();
  while (since(t0) < 1.0 || reps < 3) {
    throw_if_stop_requested();
    obj.evaluate(ptr.data(), ptr.size(), out);
    ++reps;
  }
  return since(t0) * 1e9 /
         (static_cast<double>(reps) * static_cast<double>(kObjectiveLanes * grid * obj.muscles()));
}

#ifdef AXO_HAVE_PAGMO
/// Our objective as a PaGMO problem: box bounds; an infeasible point
/// (docs/reference/model.md#calibration-bounds-and-constraints constraints) costs 1e6 (1 +
/// violation), PaGMO's PSO and CMA-ES being unconstrained. One point at a time through the scalar
/// reference path (PaGMO's algorithms do not batch).
struct PagmoMuscleProblem {
  const MuscleCalibrationProblem* p{nullptr};
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    throw_if_stop_requested();  // PaGMO passes the exception on: Ctrl-C within one evaluation
    const Evaluation e = (*p)(x);
    return {e.violation > 0 ? 1e6 * (1 + e.violation) : e.objective};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {p->lower(), p->upper()};
  }
  std::string get_name() const { return "axo muscle calibration"; }
};
#endif

struct Row {
  std::vector<std::pair<double, double>> trace;  ///< (seconds, best fit MSE) per generation
  std::string name;
  bool is_default{false};
  double wall_s{}, fit_mse{}, validation{};
  long evaluations{};
  std::optional<double> time_to_pagmo_s, time_to_floor_s;
  std::vector<double> x;                  ///< the result (ours)
  std::optional<ZeroReadingSplit> zeros;  ///< the result's fit MSE at and off the zero readings
  std::vector<std::string> prior_from;    ///< the cases whose results made the prior
};

/// The first time the trace is at or below `level`.
std::optional<double> time_to(const std::vector<std::pair<double, double>>& trace, double level) {
  for (const auto& [t, v] : trace)
    if (v <= level) return t;
  return std::nullopt;
}

/// Seconds per call of f, repeated for at least a second.
double seconds_per_call(const std::function<void()>& f) {
  f();  // warm (the pool's threads, the caches)
  int reps = 0;
  const auto t0 = Clock::now();
  while (since(t0) < 1.0 || reps < 3) {
    throw_if_stop_requested();
    f();
    ++reps;
  }
  return since(t0) / reps;
}

/// A simulated session written under `work` (true offsets), its manifest's path.
std::string bench_session(const std::string& work, const std::string& name,
                          const runtime::MuscleRuntimeConfig& truth,
                          const std::vector<SessionExerciseSpec>& exercises, std::uint64_t seed) {
  const fs::path dir = fs::path(work) / name;
  fs::create_directories(dir);
  const SyntheticSession s = simulate_session(truth, exercises, seed, "S-BENCH", true);
  for (const auto& [file, text] : s.files) write_file_atomically((dir / file).string(), text);
  return (dir / "session.json").string();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int parallel_efficiency(const std::string& work, int threads, int repeats,
                        const std::string& json_out) {
  install_interrupt_handlers("axo-bench");
  try {
    nlohmann::json report = {{"threads", threads},
                             {"repeats", repeats},
                             {"hardware_concurrency", std::thread::hardware_concurrency()},
                             {"cases", nlohmann::json::array()}};
    std::printf("%-26s %-34s %10s %10s %8s %10s %s\n", "session / model", "work", "1 thread",
                (std::to_string(threads) + " threads").c_str(), "speedup", "efficiency",
                "identical");
    const std::vector<std::pair<std::string, std::vector<SessionExerciseSpec>>> sessions = {
        {"bundled", bundled_wearer_exercises()}, {"thesis-protocol", thesis_protocol_exercises()}};
    for (const auto& [name, exercises] : sessions)
      for (const std::string model : {"2-muscle", "4-muscle"}) {
        runtime::MuscleRuntimeConfig truth = bundled_wearer_truth();
        if (model == "2-muscle") truth = two_muscle_truth(truth);
        const std::string manifest =
            bench_session(work, "parallel-" + name + "-" + model, truth, exercises, 1);
        const MuscleModelSetup setup = thesis_muscle_model(model);
        const CalibrationData data = load_calibration_data(manifest, setup);
        const MuscleCalibrationProblem problem(data);
        const MuscleObjective obj(data);
        const MuscleFitProblem fit(obj, setup);
        RandomStream rng(5);
        std::vector<std::vector<double>> xs;
        while (xs.size() < 24) {
          std::vector<double> x(problem.dimension());
          for (std::size_t d = 0; d < x.size(); ++d)
            x[d] = rng.uniform(problem.lower()[d], problem.upper()[d]);
          if (obj.violation(x.data()) == 0) xs.push_back(x);
        }
        // The polish's Jacobian at the first candidate, with the polish's steps: one column per
        // free parameter (the delays held).
        const auto [columns, steps] = difference_columns(fit, xs[0]);
        struct Work {
          std::string what;
          std::function<std::string(int)> run;  ///< returns a digest of its result
        };
        const auto digest = [](const auto& values) {
          std::string s;
          for (double v : values) s += std::to_string(std::bit_cast<std::uint64_t>(v)) + ",";
          return s;
        };
        std::vector<Work> works = {
            {"CMA-ES generation (24 candidates)",
             [&](int t) {
               std::vector<Evaluation> out;
               fit.evaluate_population(xs, out, t);
               std::vector<double> v;
               for (const auto& e : out) v.push_back(e.objective);
               return digest(v);
             }},
            {"polish Jacobian (" + std::to_string(columns.size()) + " columns)",
             [&, r = std::vector<double>(obj.fit_samples()),
              J = std::vector<std::vector<double>>(
                  columns.size(), std::vector<double>(obj.fit_samples()))](int t) mutable {
               std::vector<double*> o;
               for (auto& c : J) o.push_back(c.data());
               fit.residuals_and_differences(xs[0].data(), columns, steps, r.data(), o, t);
               std::vector<double> v{r[r.size() / 2]};
               for (const auto& c : J) v.push_back(c[c.size() / 2]);
               return digest(v);
             }},
            {"default calibration (cmaes-lm)", [&](int t) {
               CalibrationRunSettings s = default_calibration_settings("cmaes-lm", model);
               s.threads = t;
               const CalibrationRun run = run_calibration(problem, s, {}, stop_flag());
               if (run.interrupted) throw Interrupted();
               return digest(run.starts[run.best].x);
             }}};
        for (const Work& w : works) {
          std::string d1, dT;
          const bool whole = w.what.rfind("default", 0) == 0;
          double t1 = 0, tT = 0;
          std::vector<double> runs1, runsT;
          if (whole) {  // long: `repeats` times each, alternating, the medians
            bool same = true;
            for (int k = 0; k < repeats; ++k) {
              auto t0 = Clock::now();
              const std::string a = w.run(1);
              runs1.push_back(since(t0));
              t0 = Clock::now();
              const std::string b = w.run(threads);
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
            tT = seconds_per_call([&] { dT = w.run(threads); });
          }
          const double speedup = t1 / tT;
          std::printf("%-26s %-34s %9.4gs %9.4gs %7.2fx %9.0f%% %s\n",
                      (name + " / " + model).c_str(), w.what.c_str(), t1, tT, speedup,
                      100 * speedup / threads, d1 == dT ? "yes" : "NO");
          std::fflush(stdout);
          report["cases"].push_back({{"session", name},
                                     {"model", model},
                                     {"work", w.what},
                                     {"one_thread_s", t1},
                                     {"threads_s", tT},
                                     {"speedup", speedup},
                                     {"efficiency", speedup / threads},
                                     {"bit_identical", d1 == dT},
                                     {"one_thread_runs_s", runs1},
                                     {"threads_runs_s", runsT}});
        }
      }
    if (!json_out.empty()) write_file_atomically(json_out, report.dump(2) + "\n");
  } catch (const Interrupted&) {
    std::fprintf(stderr, "axo-bench: interrupted; nothing written\n");
    return axo::cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-bench: " << e.what() << "\n";
    return axo::cli::kBadInput;
  }
  return axo::cli::kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"axo-bench: benchmarks that print figures"};
  auto* cal = app.add_subcommand(
      "calibration",
      "Our default muscle calibration beside PaGMO's PSO (thesis settings) and CMA-ES on the same "
      "objective; without --session on simulated wearers, true offsets in the manifest: the "
      "bundled and the second wearer on the bench and the thesis protocol, and the held-out "
      "wearers, each generated by the 2- and the 4-muscle model");
  std::string session, json_out, work = "build/bench-sessions";
  std::vector<std::string> models_wanted{"2-muscle", "4-muscle"};
  std::uint64_t seed = 1;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool skip_pagmo = false, pagmo_cmaes = false, more = false, skip_prior = false,
       skip_thesis = false, skip_held_out = false;
  std::string pagmo_from;
  cal->add_option("--session", session,
                  "A session manifest (its truth.pack.json, if beside it "
                  "and of the model, gives the noise floor)")
      ->check(CLI::ExistingFile);
  cal->add_option("--model", models_wanted, "Models to run")->capture_default_str();
  cal->add_option("--json", json_out, "Write the table as JSON");
  cal->add_option("--seed", seed, "Seed of every optimizer")->capture_default_str();
  cal->add_option("--threads", threads, "Threads for our calibration")
      ->check(axo::cli::count_from(1, 1024))
      ->capture_default_str();
  cal->add_option("--work", work, "Folder for the generated sessions")->capture_default_str();
  cal->add_flag("--skip-pagmo", skip_pagmo, "Only our optimizers");
  cal->add_option("--pagmo-from", pagmo_from,
                  "Take PaGMO's rows from an earlier --json report of the same sessions (used "
                  "only where the noise floor recomputed now is the same)")
      ->check(CLI::ExistingFile);
  cal->add_flag("--pagmo-cmaes", pagmo_cmaes, "Also PaGMO's CMA-ES");
  bool pagmo_only = false;
  cal->add_flag("--pagmo-only", pagmo_only,
                "Only PaGMO's rows (for a later --pagmo-from: they do not depend on our code)");
  cal->add_flag("--more", more, "Also our PSO with the thesis's settings, and pso-lm");
  cal->add_flag("--skip-prior", skip_prior, "No runs with a prior from the other wearers");
  cal->add_flag("--skip-thesis", skip_thesis, "No thesis-protocol sessions");
  cal->add_flag("--skip-held-out", skip_held_out, "No held-out wearers");
  std::vector<std::string> wearers_wanted, known_wearers = {"bundled", "second"};
  for (const std::string& h : held_out_wearer_names()) known_wearers.push_back(h);
  cal->add_option("--wearer", wearers_wanted,
                  "Only these wearers' cases (a prior then comes from the other wearers run)")
      ->check(CLI::IsMember(known_wearers));
  auto* par = app.add_subcommand(
      "parallel",
      "Parallel efficiency of the persistent worker pool on this machine: a CMA-ES generation "
      "(24 candidates), the polish's Jacobian (one column per free parameter) and a whole "
      "default calibration, on 1 and on --threads threads, on the bundled wearer and a "
      "thesis-protocol session; checks that the results are bit-identical");
  int par_threads = 2;
  par->add_option("--threads", par_threads, "Threads to compare with one")
      ->check(axo::cli::count_from(2, 1024))
      ->capture_default_str();
  par->add_option("--work", work, "Folder for the generated sessions")->capture_default_str();
  int par_repeats = 3;
  par->add_option("--repeats", par_repeats,
                  "Whole calibrations timed this many times on each thread count, alternating; "
                  "the medians are printed (one run of a few seconds varies by 10 % here)")
      ->check(axo::cli::count_from(1, 100))
      ->capture_default_str();
  par->add_option("--json", json_out, "Write the figures as JSON");
  app.require_subcommand(1);
  app.footer(axo::cli::exit_codes_footer());
  axo::cli::add_version_flag(app, "axo-bench");
  if (const int code = axo::cli::parse(app, argc, argv); code >= 0) return code;
  quiet_solver_logging();
  install_interrupt_handlers("axo-bench");
  if (par->parsed()) return parallel_efficiency(work, par_threads, par_repeats, json_out);
  try {
    if (!json_out.empty()) {  // before minutes of work
      const fs::path parent = fs::path(json_out).parent_path();
      check_folder_writable(parent.empty() ? "." : parent.string());
    }
    std::vector<Case> cases;
    if (!session.empty()) {
      const fs::path truth_path = fs::path(session).parent_path() / "truth.pack.json";
      for (const auto& m : models_wanted) {
        Case c{session, session, m, std::nullopt, session, "given", false, "", NAN};
        if (fs::exists(truth_path)) {
          const auto t =
              runtime::load_muscle_pack(read_pack_file(truth_path.string()), truth_path.string());
          if (t->model == m) c.truth = *t;
        }
        cases.push_back(c);
      }
    } else {
      // The bench protocol (1 + 1 fit exercises) and the thesis's (3 + 3) on the bundled and the
      // second wearer; then the held-out wearers (bench protocol at their own Kin-Com speed,
      // their own noise), last, reported apart.
      struct Spec {
        std::string wearer, protocol;
        bool held_out;
      };
      std::vector<Spec> specs = {{"bundled", "bench", false}, {"second", "bench", false}};
      if (!skip_thesis) {
        specs.push_back({"bundled", "thesis", false});
        specs.push_back({"second", "thesis", false});
      }
      if (!skip_held_out)
        for (const std::string& h : held_out_wearer_names()) {
          const bool thesis = held_out_wearer(h).thesis_protocol;
          if (!thesis || !skip_thesis) specs.push_back({h, thesis ? "thesis" : "bench", true});
        }
      if (!wearers_wanted.empty()) {
        for (const std::string& w : wearers_wanted)
          if (std::none_of(specs.begin(), specs.end(),
                           [&](const Spec& sp) { return sp.wearer == w; }))
            throw std::invalid_argument("--wearer " + w + ": not one of this run's wearers");
        std::erase_if(specs, [&](const Spec& sp) {
          return std::find(wearers_wanted.begin(), wearers_wanted.end(), sp.wearer) ==
                 wearers_wanted.end();
        });
      }
      for (const Spec& sp : specs)
        for (const auto& m : models_wanted) {
          runtime::MuscleRuntimeConfig truth =
              sp.wearer == "second" ? second_wearer_truth() : bundled_wearer_truth();
          std::vector<SessionExerciseSpec> exercises =
              sp.protocol == "thesis" ? thesis_protocol_exercises() : bundled_wearer_exercises();
          SessionNoise noise;
          std::string implausible;
          if (sp.held_out) {
            const HeldOutWearer w = held_out_wearer(sp.wearer);
            implausible = w.implausible;
            truth = w.truth;
            exercises = at_speed(exercises, w.speed_deg_s);
            noise = w.noise;
          }
          if (m == "2-muscle") truth = two_muscle_truth(truth);
          throw_if_stop_requested();
          // The bench protocol's sessions keep the names and seeds they always had.
          const std::string tag = sp.protocol == "thesis" ? sp.wearer + "-thesis" : sp.wearer;
          const fs::path dir = fs::path(work) / (tag + "-" + m);
          fs::create_directories(dir);
          const SyntheticSession s = simulate_session(
              truth, exercises, derive_seed(seed, tag == sp.wearer ? sp.wearer + m : tag + m),
              "S-BENCH", true, std::nullopt, noise);
          for (const auto& [name, text] : s.files)
            write_file_atomically((dir / name).string(), text);
          // Beside the session, so that `--session` reruns one case with its noise floor.
          write_file_atomically((dir / "truth.pack.json").string(), s.truth_pack.dump(2) + "\n");
          const double noise_Nm = noise.force_noise_N * kSimulatedLeverArm_m;
          cases.push_back({tag + "/" + m, (dir / "session.json").string(), m,
                           *runtime::load_muscle_pack(s.truth_pack, "truth"), sp.wearer,
                           sp.protocol, sp.held_out, implausible, noise_Nm * noise_Nm});
        }
    }
    // PaGMO's rows from an earlier report of the same sessions (its results do not depend on
    // our code): by case, used only when the noise floor recomputed here is the same.
    nlohmann::json pagmo_rows = nlohmann::json::object();
    if (!pagmo_from.empty()) {
      const nlohmann::json old = nlohmann::json::parse(read_text_file(pagmo_from));
      for (const auto& r : old.at("runs")) {
        // A report that itself reused rows names them "pagmo-pso (earlier run)": the same rows.
        std::string name = r.at("name").get<std::string>();
        const std::string reused = " (earlier run)";
        if (name.size() > reused.size() &&
            name.compare(name.size() - reused.size(), reused.size(), reused) == 0)
          name.resize(name.size() - reused.size());
        if (name.rfind("pagmo", 0) == 0)
          pagmo_rows[r.at("case").get<std::string>() + "|" + name] = r;
      }
    }
    nlohmann::json report = {
        {"machine",
         {{"threads", threads}, {"hardware_concurrency", std::thread::hardware_concurrency()}}},
        {"seed", seed},
        {"ns_per_sample_muscle", nlohmann::json::object()},
        {"targets",
         {{"floor_ratio", 1.05},
          {"two_muscle_s", 5.0},
          {"four_muscle_s", 30.0},
          {"pagmo_time_fraction", 0.1}}},
        {"runs", nlohmann::json::array()}};
    std::printf("%-22s %-28s %8s %8s %11s %7s %8s %8s %8s\n", "case", "optimizer", "wall_s",
                "evals", "fit_mse", "/floor", "val_nmse", "t_floor", "t_pso");
    struct Done {
      Case c;
      double floor;
      std::optional<ZeroReadingSplit> floor_zeros;  ///< the truth's: what the floor is made of
      std::vector<Row> rows;
      std::optional<double> pagmo_pso_final, pagmo_pso_wall;
    };
    std::vector<Done> done;
    // What the floor and the fit MSE are made of: the samples the Kin-Com read as zero
    // (kincom_zero_readings.hpp) and the others, with the force noise's own floor beside them.
    const auto zero_readings_json = [](const Done& d, const Row& r) {
      if (!d.floor_zeros) return nlohmann::json(nullptr);
      const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; };
      nlohmann::json j = {{"fraction", d.floor_zeros->zero_fraction()},
                          {"floor_at_zeros_mse", d.floor_zeros->zero_part_Nm2},
                          {"floor_where_read_mse", d.floor_zeros->read_mse_Nm2},
                          {"force_noise_mse", num(d.c.force_noise_Nm2)}};
      if (r.zeros) {
        j["fit_at_zeros_mse"] = r.zeros->zero_part_Nm2;
        j["fit_where_read_mse"] = r.zeros->read_mse_Nm2;
      }
      return j;
    };
    const auto print_row = [&](const Done& d, const Row& r) {
      const auto opt = [](const std::optional<double>& v) {
        return v ? std::to_string(*v).substr(0, 6) : std::string("-");
      };
      std::printf("%-22s %-28s %8.2f %8ld %11.5g %7.3f %8.4f %8s %8s%s\n", d.c.label.c_str(),
                  r.name.c_str(), r.wall_s, r.evaluations, r.fit_mse, r.fit_mse / d.floor,
                  r.validation, opt(r.time_to_floor_s).c_str(), opt(r.time_to_pagmo_s).c_str(),
                  case_mark(d.c).c_str());
      std::fflush(stdout);
      report["runs"].push_back(
          {{"case", d.c.label},
           {"session", d.c.manifest},
           {"wearer", d.c.wearer},
           {"protocol", d.c.protocol},
           {"held_out", d.c.held_out},
           {"implausible",
            d.c.implausible.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.c.implausible)},
           {"name", r.name},
           {"model", d.c.model},
           {"default", r.is_default},
           {"wall_s", r.wall_s},
           {"evaluations", r.evaluations},
           {"fit_mse", std::isfinite(r.fit_mse) ? nlohmann::json(r.fit_mse) : nullptr},
           {"noise_floor_mse", std::isfinite(d.floor) ? nlohmann::json(d.floor) : nullptr},
           {"floor_ratio",
            std::isfinite(r.fit_mse / d.floor) ? nlohmann::json(r.fit_mse / d.floor) : nullptr},
           {"validation_nmse",
            std::isfinite(r.validation) ? nlohmann::json(r.validation) : nullptr},
           {"time_to_1.05_floor_s",
            r.time_to_floor_s ? nlohmann::json(*r.time_to_floor_s) : nullptr},
           {"time_to_pagmo_pso_final_s",
            r.time_to_pagmo_s ? nlohmann::json(*r.time_to_pagmo_s) : nullptr},
           {"pagmo_pso_wall_s", d.pagmo_pso_wall ? nlohmann::json(*d.pagmo_pso_wall) : nullptr},
           {"prior_from", r.prior_from},
           {"zero_readings", zero_readings_json(d, r)},
           {"trace", r.trace}});
    };
    // Ours: a calibration with axo-fit-muscle's defaults (and, given, a prior), timed, traced.
    const auto ours = [&](const Done& d, const MuscleCalibrationProblem& problem,
                          const MuscleObjective& obj, const CalibrationData& data,
                          CalibrationRunSettings s, const std::string& name) {
      s.seed = seed;
      s.threads = threads;
      const auto t0 = Clock::now();
      std::vector<std::pair<double, double>> trace;
      s.on_generation = [&](double best) { trace.emplace_back(since(t0), best); };
      const CalibrationRun run = run_calibration(problem, s, {}, stop_flag());
      if (run.interrupted) throw Interrupted();
      Row r;
      r.name = name;
      r.wall_s = since(t0);
      for (const auto& st : run.starts) r.evaluations += st.evaluations;
      const auto& best = run.starts[run.best];
      r.fit_mse = best.best.violation > 0 ? NAN : best.best.objective;
      r.validation = validation_nmse(obj, data, best.x);
      r.x = best.x;
      if (best.best.violation <= 0) r.zeros = split_at_zero_readings(obj, r.x);
      r.trace = std::move(trace);
      r.trace.emplace_back(r.wall_s, r.fit_mse);
      for (std::size_t k = 0; k < run.best_after.size(); ++k)  // the end of each start
        r.trace.emplace_back(run.finished_at_s[k], run.best_after[k]);
      std::stable_sort(r.trace.begin(), r.trace.end());
      if (d.pagmo_pso_final) r.time_to_pagmo_s = time_to(r.trace, *d.pagmo_pso_final);
      if (std::isfinite(d.floor)) r.time_to_floor_s = time_to(r.trace, 1.05 * d.floor);
      return r;
    };
    for (const Case& c : cases) {
      throw_if_stop_requested();
      const MuscleModelSetup setup = thesis_muscle_model(c.model);
      const CalibrationData data = load_calibration_data(c.manifest, setup);
      const MuscleCalibrationProblem problem(data);
      const MuscleObjective obj(data);
      report["ns_per_sample_muscle"][c.model] = kernel_cost(obj, problem, seed);
      Done d{c, NAN, {}, {}, {}, {}};
      if (c.truth) {
        const std::vector<double> truth = encode(*c.truth, setup);
        d.floor = obj(truth).objective;
        d.floor_zeros = split_at_zero_readings(obj, truth);
      }
      std::vector<std::string> pagmo_algos;
      if (!skip_pagmo) pagmo_algos.push_back("pagmo-pso");
      if (!skip_pagmo && pagmo_cmaes) pagmo_algos.push_back("pagmo-cmaes");
      for (const std::string& algo : pagmo_algos) {
        Row r;
        r.name = algo;
        const std::string key = c.label + "|" + algo;
        if (pagmo_rows.contains(key) && pagmo_rows[key]["noise_floor_mse"].is_number() &&
            pagmo_rows[key]["noise_floor_mse"].get<double>() == d.floor) {
          const auto& o = pagmo_rows[key];
          r.wall_s = o["wall_s"];
          r.evaluations = o["evaluations"];
          r.fit_mse = o["fit_mse"].is_number() ? o["fit_mse"].get<double>() : NAN;
          r.validation =
              o["validation_nmse"].is_number() ? o["validation_nmse"].get<double>() : NAN;
          r.name += " (earlier run)";
        } else {
#ifdef AXO_HAVE_PAGMO
          pagmo::problem prob{PagmoMuscleProblem{&problem}};
          const auto t0 = Clock::now();
          pagmo::population pop(prob, 25u, static_cast<unsigned>(seed));
          pagmo::algorithm a =
              algo == "pagmo-pso"
                  ? pagmo::algorithm{pagmo::pso(500u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false,
                                                static_cast<unsigned>(seed))}
                  : pagmo::algorithm{pagmo::cmaes(500u, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false,
                                                  true, static_cast<unsigned>(seed))};
          pop = a.evolve(pop);
          r.wall_s = since(t0);
          r.evaluations = static_cast<long>(pop.get_problem().get_fevals());
          const auto x = pop.champion_x();
          r.fit_mse = problem(x).violation > 0 ? NAN : problem(x).objective;
          r.validation = validation_nmse(obj, data, x);
#else
          continue;
#endif
        }
        if (algo == "pagmo-pso") {
          d.pagmo_pso_final = r.fit_mse;
          d.pagmo_pso_wall = r.wall_s;
        }
        print_row(d, r);
        d.rows.push_back(r);
      }
      if (pagmo_only) {
        done.push_back(std::move(d));
        continue;
      }
      Row def = ours(d, problem, obj, data, default_calibration_settings("cmaes-lm", c.model),
                     "axo default (cmaes-lm)");
      def.is_default = true;
      print_row(d, def);
      d.rows.push_back(def);
      if (more) {
        CalibrationRunSettings pso = default_calibration_settings("pso", c.model);
        pso.starts = 1;
        Row r = ours(d, problem, obj, data, pso, "axo pso (thesis settings)");
        print_row(d, r);
        r = ours(d, problem, obj, data, default_calibration_settings("pso-lm", c.model),
                 "axo pso-lm");
        print_row(d, r);
      }
      done.push_back(std::move(d));
    }
    // With a prior: each case again, the CMA-ES starting from the other wearers' results (the
    // default rows above, same model, never the same person's other session).
    if (!skip_prior && !pagmo_only && session.empty())
      for (Done& d : done) {
        throw_if_stop_requested();
        const MuscleModelSetup setup = thesis_muscle_model(d.c.model);
        const CalibrationData data = load_calibration_data(d.c.manifest, setup);
        const MuscleCalibrationProblem problem(data);
        const MuscleObjective obj(data);
        std::vector<runtime::MuscleRuntimeConfig> configs;
        std::vector<std::string> from;
        for (const Done& o : done)
          if (o.c.model == d.c.model && o.c.wearer != d.c.wearer)
            for (const Row& r : o.rows)
              if (r.is_default && std::isfinite(r.fit_mse)) {
                const CalibrationData od = load_calibration_data(o.c.manifest, setup);
                configs.push_back(MuscleCalibrationProblem(od).config(r.x));
                from.push_back(o.c.label);
              }
        if (configs.empty()) continue;
        const MusclePrior prior = muscle_prior(configs, setup);
        CalibrationRunSettings s = default_calibration_settings("cmaes-lm", d.c.model);
        s.cmaes.initial_mean = prior.mean;
        s.cmaes.initial_steps = prior.spread;
        Row r = ours(d, problem, obj, data, s, "axo default + prior");
        r.prior_from = from;
        print_row(d, r);
        d.rows.push_back(r);
      }
    // The targets, case by case.
    std::printf(
        "\ntargets: <= 1.05 x floor within 5 s (2-muscle) / 30 s (4-muscle); PaGMO PSO's "
        "final within 1/10 of its time\n");
    for (const Done& d : done) {
      const double budget = d.c.model == "2-muscle" ? 5.0 : 30.0;
      for (const Row& r : d.rows) {
        if (r.name.rfind("axo default", 0) != 0) continue;
        const bool floor_met = r.time_to_floor_s && *r.time_to_floor_s <= budget;
        const bool pagmo_met =
            d.pagmo_pso_wall && r.time_to_pagmo_s && *r.time_to_pagmo_s <= 0.1 * *d.pagmo_pso_wall;
        std::printf("%-22s %-22s floor: %-4s (%s)  pagmo/10: %s%s\n", d.c.label.c_str(),
                    r.name.c_str() + 4, floor_met ? "met" : "NOT",
                    r.time_to_floor_s
                        ? (std::to_string(*r.time_to_floor_s).substr(0, 5) + " s").c_str()
                        : "never",
                    !d.pagmo_pso_wall ? "-"
                    : pagmo_met       ? "met"
                                      : "NOT",
                    case_mark(d.c).c_str());
      }
    }
    // The floor is the truth's fit MSE; where the Kin-Com reads zero the truth's torque against
    // the effort counts in full, so the floor can be far above the force noise's.
    std::printf(
        "\nwhat the floor is made of (N^2 m^2): the truth's and our default's fit MSE at the "
        "samples the Kin-Com read as zero (their part of the MSE) and where it read (the MSE "
        "there), beside the force noise's (sigma_F l)^2\n%-22s %6s %10s %10s %10s %10s %10s "
        "%10s\n",
        "case", "zeros", "floor", "at zeros", "where read", "noise", "ours: at 0", "where read");
    for (const Done& d : done) {
      if (!d.floor_zeros) continue;
      const Row* def = nullptr;
      for (const Row& r : d.rows)
        if (r.is_default) def = &r;
      const auto text = [](double v) {
        if (!std::isfinite(v)) return std::string("-");  // a given session's noise is unknown
        char b[32];
        std::snprintf(b, sizeof b, "%.4g", v);
        return std::string(b);
      };
      const bool ours = def && def->zeros;
      std::printf("%-22s %5.1f%% %10.4g %10.4g %10.4g %10s %10s %10s%s\n", d.c.label.c_str(),
                  100 * d.floor_zeros->zero_fraction(), d.floor, d.floor_zeros->zero_part_Nm2,
                  d.floor_zeros->read_mse_Nm2, text(d.c.force_noise_Nm2).c_str(),
                  text(ours ? def->zeros->zero_part_Nm2 : NAN).c_str(),
                  text(ours ? def->zeros->read_mse_Nm2 : NAN).c_str(), case_mark(d.c).c_str());
    }
    std::printf("kernel: %s ns per (sample x muscle), one core\n",
                report["ns_per_sample_muscle"].dump().c_str());
    if (!json_out.empty()) write_file_atomically(json_out, report.dump(2) + "\n");
  } catch (const Interrupted&) {
    std::fprintf(stderr, "axo-bench: interrupted; the rows above are complete, nothing written\n");
    return axo::cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-bench: " << e.what() << "\n";
    return axo::cli::kBadInput;
  }
  return axo::cli::kSuccess;
}
