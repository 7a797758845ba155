#include "calibration_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "axo/cli/cli_conventions.hpp"
#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/atomic_file.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/muscle/kincom_zero_readings.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_objective.hpp"
#include "axo/ident/muscle/muscle_prior.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/synth/held_out_wearers.hpp"
#include "axo/ident/synth/synthetic_session.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "bench_support.hpp"

#ifdef AXO_HAVE_PAGMO
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

namespace axo::bench {

using namespace axo::ident;
namespace fs = std::filesystem;

namespace {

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

#ifdef AXO_HAVE_PAGMO
/// Our objective as a PaGMO problem: box bounds; an infeasible point
/// (docs/reference/model.md#calibration-bounds-and-constraints constraints) costs 1e6 (1 +
/// violation), PaGMO's PSO and CMA-ES being unconstrained. One point at a time through the scalar
/// reference path (PaGMO's algorithms do not batch).
struct PagmoMuscleProblem {
  const ReferenceMuscleObjective* p{nullptr};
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

/// A case run: its floor (the truth's fit MSE), what the floor is made of, its rows.
struct Done {
  Case c;
  double floor;
  std::optional<ZeroReadingSplit> floor_zeros;  ///< the truth's: what the floor is made of
  std::vector<Row> rows;
  std::optional<double> pagmo_pso_final, pagmo_pso_wall;
};

/// What the floor and the fit MSE are made of: the samples the Kin-Com read as zero
/// (kincom_zero_readings.hpp) and the others, with the force noise's own floor beside them.
nlohmann::json zero_readings_json(const Done& d, const Row& r) {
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
}

/// The bench protocol (1 + 1 fit exercises) and the thesis's (3 + 3) on the bundled and the
/// second wearer; then the held-out wearers (bench protocol at their own Kin-Com speed, their
/// own noise), last, reported apart.
struct Spec {
  std::string wearer, protocol;
  bool held_out;
};

std::vector<Spec> case_specs(const CalibrationBenchOptions& o) {
  std::vector<Spec> specs = {{"bundled", "bench", false}, {"second", "bench", false}};
  if (!o.skip_thesis) {
    specs.push_back({"bundled", "thesis", false});
    specs.push_back({"second", "thesis", false});
  }
  if (!o.skip_held_out)
    for (const std::string& h : held_out_wearer_names()) {
      const bool thesis = held_out_wearer(h).thesis_protocol;
      if (!thesis || !o.skip_thesis) specs.push_back({h, thesis ? "thesis" : "bench", true});
    }
  if (!o.wearers.empty()) {
    for (const std::string& w : o.wearers)
      if (std::none_of(specs.begin(), specs.end(), [&](const Spec& sp) { return sp.wearer == w; }))
        throw std::invalid_argument("--wearer " + w + ": not one of this run's wearers");
    std::erase_if(specs, [&](const Spec& sp) {
      return std::find(o.wearers.begin(), o.wearers.end(), sp.wearer) == o.wearers.end();
    });
  }
  return specs;
}

/// One simulated case: the session written under `work` (beside it its truth, so that
/// `--session` reruns one case with its noise floor).
Case simulated_case(const Spec& sp, const std::string& m, const CalibrationBenchOptions& o) {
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
  const fs::path dir = fs::path(o.work) / (tag + "-" + m);
  fs::create_directories(dir);
  const SyntheticSession s = simulate_session(
      truth, exercises, derive_seed(o.seed, tag == sp.wearer ? sp.wearer + m : tag + m), "S-BENCH",
      true, std::nullopt, noise);
  for (const auto& [name, text] : s.files) write_file_atomically((dir / name).string(), text);
  write_file_atomically((dir / "truth.pack.json").string(), s.truth_pack.dump(2) + "\n");
  const double noise_Nm = noise.force_noise_N * kSimulatedLeverArm_m;
  return {tag + "/" + m,
          (dir / "session.json").string(),
          m,
          *runtime::load_muscle_pack(s.truth_pack, "truth"),
          sp.wearer,
          sp.protocol,
          sp.held_out,
          implausible,
          noise_Nm * noise_Nm};
}

std::vector<Case> bench_cases(const CalibrationBenchOptions& o) {
  std::vector<Case> cases;
  if (!o.session.empty()) {
    const fs::path truth_path = fs::path(o.session).parent_path() / "truth.pack.json";
    for (const auto& m : o.models) {
      Case c{o.session, o.session, m, std::nullopt, o.session, "given", false, "", NAN};
      if (fs::exists(truth_path)) {
        const auto t =
            runtime::load_muscle_pack(read_pack_file(truth_path.string()), truth_path.string());
        if (t->model == m) c.truth = *t;
      }
      cases.push_back(c);
    }
    return cases;
  }
  for (const Spec& sp : case_specs(o))
    for (const auto& m : o.models) cases.push_back(simulated_case(sp, m, o));
  return cases;
}

/// PaGMO's rows from an earlier report of the same sessions (its results do not depend on our
/// code), by "case|name".
nlohmann::json earlier_pagmo_rows(const std::string& path) {
  nlohmann::json pagmo_rows = nlohmann::json::object();
  if (path.empty()) return pagmo_rows;
  const nlohmann::json old = nlohmann::json::parse(read_text_file(path));
  for (const auto& r : old.at("runs")) {
    // A report that itself reused rows names them "pagmo-pso (earlier run)": the same rows.
    std::string name = r.at("name").get<std::string>();
    const std::string reused = " (earlier run)";
    if (name.size() > reused.size() &&
        name.compare(name.size() - reused.size(), reused.size(), reused) == 0)
      name.resize(name.size() - reused.size());
    if (name.rfind("pagmo", 0) == 0) pagmo_rows[r.at("case").get<std::string>() + "|" + name] = r;
  }
  return pagmo_rows;
}

/// One case's objective, loaded once.
struct CaseObjective {
  MuscleModelSetup setup;
  CalibrationData data;
  ReferenceMuscleObjective problem;
  FastMuscleObjective obj;
  explicit CaseObjective(const Case& c)
      : setup(thesis_muscle_model(c.model)),
        data(load_calibration_data(c.manifest, setup)),
        problem(data),
        obj(data) {}
};

class CalibrationBench {
 public:
  explicit CalibrationBench(const CalibrationBenchOptions& o)
      : o_(o), pagmo_rows_(earlier_pagmo_rows(o.pagmo_from)) {
    report_ = {
        {"machine",
         {{"threads", o.threads}, {"hardware_concurrency", std::thread::hardware_concurrency()}}},
        {"seed", o.seed},
        {"ns_per_sample_muscle", nlohmann::json::object()},
        {"targets",
         {{"floor_ratio", 1.05},
          {"two_muscle_s", 5.0},
          {"four_muscle_s", 30.0},
          {"pagmo_time_fraction", 0.1}}},
        {"runs", nlohmann::json::array()}};
  }

  void run(const std::vector<Case>& cases) {
    std::printf("%-22s %-28s %8s %8s %11s %7s %8s %8s %8s\n", "case", "optimizer", "wall_s",
                "evals", "fit_mse", "/floor", "val_nmse", "t_floor", "t_pso");
    for (const Case& c : cases) run_case(c);
    if (!o_.skip_prior && !o_.pagmo_only && o_.session.empty())
      for (Done& d : done_) run_with_prior(d);
    print_targets();
    print_floors();
    std::printf("kernel: %s ns per (sample x muscle), one core\n",
                report_["ns_per_sample_muscle"].dump().c_str());
    if (!o_.json_out.empty()) write_file_atomically(o_.json_out, report_.dump(2) + "\n");
  }

 private:
  void print_row(const Done& d, const Row& r) {
    const auto opt = [](const std::optional<double>& v) {
      return v ? std::to_string(*v).substr(0, 6) : std::string("-");
    };
    std::printf("%-22s %-28s %8.2f %8ld %11.5g %7.3f %8.4f %8s %8s%s\n", d.c.label.c_str(),
                r.name.c_str(), r.wall_s, r.evaluations, r.fit_mse, r.fit_mse / d.floor,
                r.validation, opt(r.time_to_floor_s).c_str(), opt(r.time_to_pagmo_s).c_str(),
                case_mark(d.c).c_str());
    std::fflush(stdout);
    report_["runs"].push_back(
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
         {"validation_nmse", std::isfinite(r.validation) ? nlohmann::json(r.validation) : nullptr},
         {"time_to_1.05_floor_s", r.time_to_floor_s ? nlohmann::json(*r.time_to_floor_s) : nullptr},
         {"time_to_pagmo_pso_final_s",
          r.time_to_pagmo_s ? nlohmann::json(*r.time_to_pagmo_s) : nullptr},
         {"pagmo_pso_wall_s", d.pagmo_pso_wall ? nlohmann::json(*d.pagmo_pso_wall) : nullptr},
         {"prior_from", r.prior_from},
         {"zero_readings", zero_readings_json(d, r)},
         {"trace", r.trace}});
  }

  /// Ours: a calibration with axo-fit-muscle's defaults (and, given, a prior), timed, traced.
  Row ours(const Done& d, const CaseObjective& co, CalibrationRunSettings s,
           const std::string& name) {
    s.seed = o_.seed;
    s.threads = o_.threads;
    const auto t0 = Clock::now();
    std::vector<std::pair<double, double>> trace;
    s.on_generation = [&](double best) { trace.emplace_back(since(t0), best); };
    const CalibrationRun run = run_calibration(co.problem, s, {}, stop_flag());
    if (run.interrupted) throw Interrupted();
    Row r;
    r.name = name;
    r.wall_s = since(t0);
    for (const auto& st : run.starts) r.evaluations += st.evaluations;
    const auto& best = run.starts[run.best];
    r.fit_mse = best.best.violation > 0 ? NAN : best.best.objective;
    r.validation = validation_nmse(co.obj, co.data, best.x);
    r.x = best.x;
    if (best.best.violation <= 0) r.zeros = split_at_zero_readings(co.obj, r.x);
    r.trace = std::move(trace);
    r.trace.emplace_back(r.wall_s, r.fit_mse);
    for (std::size_t k = 0; k < run.best_after.size(); ++k)  // the end of each start
      r.trace.emplace_back(run.finished_at_s[k], run.best_after[k]);
    std::stable_sort(r.trace.begin(), r.trace.end());
    if (d.pagmo_pso_final) r.time_to_pagmo_s = time_to(r.trace, *d.pagmo_pso_final);
    if (std::isfinite(d.floor)) r.time_to_floor_s = time_to(r.trace, 1.05 * d.floor);
    return r;
  }

  /// PaGMO's row of `algo`, from the earlier report when its floor is the
  /// same, else run here.
  std::optional<Row> pagmo_row(const Done& d, const CaseObjective& co, const std::string& algo) {
    Row r;
    r.name = algo;
    const std::string key = d.c.label + "|" + algo;
    if (pagmo_rows_.contains(key) && pagmo_rows_[key]["noise_floor_mse"].is_number() &&
        pagmo_rows_[key]["noise_floor_mse"].get<double>() == d.floor) {
      const auto& o = pagmo_rows_[key];
      r.wall_s = o["wall_s"];
      r.evaluations = o["evaluations"];
      r.fit_mse = o["fit_mse"].is_number() ? o["fit_mse"].get<double>() : NAN;
      r.validation = o["validation_nmse"].is_number() ? o["validation_nmse"].get<double>() : NAN;
      r.name += " (earlier run)";
      return r;
    }
#ifdef AXO_HAVE_PAGMO
    const std::uint64_t seed = o_.seed;
    pagmo::problem prob{PagmoMuscleProblem{&co.problem}};
    const auto t0 = Clock::now();
    pagmo::population pop(prob, 25u, static_cast<unsigned>(seed));
    pagmo::algorithm a =
        algo == "pagmo-pso"
            ? pagmo::algorithm{pagmo::pso(500u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false,
                                          static_cast<unsigned>(seed))}
            : pagmo::algorithm{pagmo::cmaes(500u, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, true,
                                            static_cast<unsigned>(seed))};
    pop = a.evolve(pop);
    r.wall_s = since(t0);
    r.evaluations = static_cast<long>(pop.get_problem().get_fevals());
    const auto x = pop.champion_x();
    r.fit_mse = co.problem(x).violation > 0 ? NAN : co.problem(x).objective;
    r.validation = validation_nmse(co.obj, co.data, x);
    return r;
#else
    (void)co;
    return std::nullopt;
#endif
  }

  void run_case(const Case& c) {
    throw_if_stop_requested();
    const CaseObjective co(c);
    report_["ns_per_sample_muscle"][c.model] = kernel_cost(co.obj, co.problem, o_.seed);
    Done d{c, NAN, {}, {}, {}, {}};
    if (c.truth) {
      const std::vector<double> truth = encode(*c.truth, co.setup);
      d.floor = co.obj(truth).objective;
      d.floor_zeros = split_at_zero_readings(co.obj, truth);
    }
    std::vector<std::string> pagmo_algos;
    if (!o_.skip_pagmo) pagmo_algos.push_back("pagmo-pso");
    if (!o_.skip_pagmo && o_.pagmo_cmaes) pagmo_algos.push_back("pagmo-cmaes");
    for (const std::string& algo : pagmo_algos) {
      const std::optional<Row> r = pagmo_row(d, co, algo);
      if (!r) continue;
      if (algo == "pagmo-pso") {
        d.pagmo_pso_final = r->fit_mse;
        d.pagmo_pso_wall = r->wall_s;
      }
      print_row(d, *r);
      d.rows.push_back(*r);
    }
    if (!o_.pagmo_only) {
      Row def =
          ours(d, co, default_calibration_settings("cmaes-lm", c.model), "axo default (cmaes-lm)");
      def.is_default = true;
      print_row(d, def);
      d.rows.push_back(def);
      if (o_.more) {
        CalibrationRunSettings pso = default_calibration_settings("pso", c.model);
        pso.starts = 1;
        print_row(d, ours(d, co, pso, "axo pso (thesis settings)"));
        print_row(d, ours(d, co, default_calibration_settings("pso-lm", c.model), "axo pso-lm"));
      }
    }
    done_.push_back(std::move(d));
  }

  /// The case again, the CMA-ES starting from the other wearers' results (the
  /// default rows, same model, never the same person's other session).
  void run_with_prior(Done& d) {
    throw_if_stop_requested();
    const CaseObjective co(d.c);
    const MuscleModelSetup& setup = co.setup;
    std::vector<runtime::MuscleRuntimeConfig> configs;
    std::vector<std::string> from;
    for (const Done& o : done_)
      if (o.c.model == d.c.model && o.c.wearer != d.c.wearer)
        for (const Row& r : o.rows)
          if (r.is_default && std::isfinite(r.fit_mse)) {
            const CalibrationData od = load_calibration_data(o.c.manifest, setup);
            configs.push_back(ReferenceMuscleObjective(od).config(r.x));
            from.push_back(o.c.label);
          }
    if (configs.empty()) return;
    const MusclePrior prior = muscle_prior(configs, setup);
    CalibrationRunSettings s = default_calibration_settings("cmaes-lm", d.c.model);
    s.cmaes.initial_mean = prior.mean;
    s.cmaes.initial_steps = prior.spread;
    Row r = ours(d, co, s, "axo default + prior");
    r.prior_from = from;
    print_row(d, r);
    d.rows.push_back(r);
  }

  void print_targets() const {
    std::printf(
        "\ntargets: <= 1.05 x floor within 5 s (2-muscle) / 30 s (4-muscle); "
        "PaGMO PSO's "
        "final within 1/10 of its time\n");
    for (const Done& d : done_) {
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
  }

  void print_floors() const {
    // The floor is the truth's fit MSE; where the Kin-Com reads zero the
    // truth's torque against the effort counts in full, so the floor can be
    // far above the force noise's.
    std::printf(
        "\nwhat the floor is made of (N^2 m^2): the truth's and our "
        "default's fit MSE at the "
        "samples the Kin-Com read as zero (their part of the MSE) and where "
        "it read (the MSE "
        "there), beside the force noise's (sigma_F l)^2\n%-22s %6s %10s %10s "
        "%10s %10s %10s "
        "%10s\n",
        "case", "zeros", "floor", "at zeros", "where read", "noise", "ours: at 0", "where read");
    for (const Done& d : done_) {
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
  }

  const CalibrationBenchOptions& o_;
  nlohmann::json pagmo_rows_;
  nlohmann::json report_;
  std::vector<Done> done_;
};

}  // namespace

int calibration_bench(const CalibrationBenchOptions& o) {
  install_interrupt_handlers("axo-bench");
  try {
    if (!o.json_out.empty()) {  // before minutes of work
      const fs::path parent = fs::path(o.json_out).parent_path();
      check_folder_writable(parent.empty() ? "." : parent.string());
    }
    CalibrationBench bench(o);
    bench.run(bench_cases(o));
  } catch (const Interrupted&) {
    std::fprintf(stderr, "axo-bench: interrupted; the rows above are complete, nothing written\n");
    return axo::cli::kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "axo-bench: " << e.what() << "\n";
    return axo::cli::kBadInput;
  }
  return axo::cli::kSuccess;
}

}  // namespace axo::bench
