#include "axo/ident/muscle/muscle_calibration_run.hpp"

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
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"

namespace axo::ident {

namespace {
/// The checkpoint format this tool writes and reads (3: a start under way is its algorithm's index,
/// state and the result before it, whatever the method).
constexpr int kCheckpointVersion = 3;
}  // namespace

CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model,
                                                    const OptimizerSettings& search) {
  if (model != "2-muscle" && model != "4-muscle")
    throw std::invalid_argument("model '" + model + "': expected 2-muscle or 4-muscle");
  CalibrationRunSettings s;
  static_cast<OptimizerSettings&>(s) = search;
  s.method = optimization_method(method).name;
  s.starts = optimization_method(method).default_starts;
  return s;
}

CalibrationRunSettings default_calibration_settings(const std::string& method,
                                                    const std::string& model) {
  if (model != "2-muscle" && model != "4-muscle")
    throw std::invalid_argument("model '" + model + "': expected 2-muscle or 4-muscle");
  return default_calibration_settings(method, model, load_muscle_fit_config(model).search);
}

CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& o,
                                            const OptimizerSettings& search) {
  CalibrationRunSettings s = default_calibration_settings(method, model, search);
  if (o.starts > 0) s.starts = o.starts;
  if (o.generations > 0) s.pso.generations = o.generations;
  if (o.evaluations > 0) {
    s.cmaes.max_evaluations = o.evaluations;
    s.evaluations = o.evaluations;
  }
  s.pso.particles = o.particles;
  s.pso.neighbours = std::min(s.pso.neighbours, s.pso.particles - 1);
  if (o.polish_iterations > 0) s.polish_iterations = o.polish_iterations;
  s.seed = o.seed;
  s.threads = o.threads;
  return s;
}

CalibrationRunSettings calibration_settings(const std::string& method, const std::string& model,
                                            const CalibrationOverrides& o) {
  if (model != "2-muscle" && model != "4-muscle")
    throw std::invalid_argument("model '" + model + "': expected 2-muscle or 4-muscle");
  return calibration_settings(method, model, o, load_muscle_fit_config(model).search);
}

nlohmann::json optimizer_record(const CalibrationRunSettings& s) {
  const OptimizationMethod& m = optimization_method(s.method);
  nlohmann::json out = {{"name", m.name}, {"starts", s.starts}, {"seed", s.seed}};
  nlohmann::json algorithms = nlohmann::json::array();
  for (const auto& a : m.build(s)) {
    algorithms.push_back(a->name());
    const nlohmann::json settings = a->settings();  // items() of a temporary would dangle
    for (const auto& [k, v] : settings.items()) out[k] = v;
  }
  out["algorithms"] = algorithms;
  return out;
}

std::string method_description(const CalibrationRunSettings& s) {
  return optimization_method(s.method).description;
}

bool method_polishes(const CalibrationRunSettings& s) {
  for (const auto& a : optimization_method(s.method).build(s))
    if (dynamic_cast<const LevenbergMarquardt*>(a.get())) return true;
  return false;
}

nlohmann::json calibration_identity(const CalibrationRunSettings& s, const std::string& model,
                                    bool thesis_emg_mode, const nlohmann::json& configuration,
                                    const std::vector<models::PackInput>& input_files) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& in : input_files) inputs[in.path] = in.sha256;
  return {{"tool_version", AXO_VERSION},
          {"model", model},
          {"emg_mode", thesis_emg_mode ? "thesis" : "causal"},
          {"configuration", configuration},
          {"optimizer", optimizer_record(s)},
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
  const MuscleOptimizerAdaptor* early{
      nullptr};  ///< the cheaper early objective, if the method has one
};

/// The early objective an algorithm of the method asks for (optimizer.hpp early_fit_samples),
/// built once per run; empty when none asks or the data hold no more samples.
struct EarlyProblem {
  std::unique_ptr<CalibrationData> data;
  std::unique_ptr<FastMuscleObjective> objective;
  std::unique_ptr<MuscleOptimizerAdaptor> problem;
};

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

/// A start under way that stopped: the algorithm it stopped in, that algorithm's state (or null:
/// it starts again), and the result of the algorithms before it (or null).
struct StartPartial {
  int start{};
  std::size_t algorithm{};
  nlohmann::json state, result;
};

/// The algorithms of the method, one after another on one start, each from the previous one's
/// best (a local method only from a feasible one); the result is the best seen, its convergence
/// the algorithms' in turn. Returns the result, or sets `stopped` where the start stood.
StartResult run_start(const MuscleOptimizerAdaptor& problem, const CalibrationRunSettings& s,
                      const OptimizerSequence& algorithms, int start, const StartContext& c,
                      const StartPartial* resume, std::optional<StartPartial>& stopped);

nlohmann::json to_json(const StartResult& r);
StartResult from_json(const nlohmann::json& j);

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
    const Optimizer& algorithm = *algorithms[a];
    if (have && acc.best.violation > 0) break;  // nothing feasible for a local method to polish
    ProgressMeter meter(c.label + ", " + algorithm.label(), algorithm.budget(),
                        algorithm.budget_unit(), c.mode);
    // An algorithm that searches on the early objective: its result is rescored on the whole.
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
      meter.update(done, (status.empty() ? "" : status + ", ") +
                             (early ? "early objective, " : "") + objective_text(best));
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
    if (better(r.best, acc.best)) {
      acc.x = r.x;
      acc.best = r.best;
    }
    for (double e : r.convergence_evaluations)
      acc.convergence_evaluations.push_back(static_cast<double>(acc.evaluations) + e);
    acc.evaluations += r.evaluations;
    acc.convergence.insert(acc.convergence.end(), r.convergence.begin(), r.convergence.end());
  }
  acc.candidates.clear();  // the start is finished: only the polish needed them
  return acc;
}

nlohmann::json to_json(const StartResult& r) {
  return {{"start", r.start},
          {"x", r.x},
          {"objective", r.best.objective},
          {"violation", r.best.violation},
          {"evaluations", r.evaluations},
          {"convergence", r.convergence},
          {"convergence_evaluations", r.convergence_evaluations},
          {"candidates", r.candidates}};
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
  if (j.contains("candidates"))
    r.candidates = j["candidates"].get<std::vector<std::vector<double>>>();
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
  if (c.value("version", 0) != kCheckpointVersion)
    throw InputError(path, 0,
                     "a checkpoint of another axo-fit-muscle (format version " +
                         c.value("version", nlohmann::json(0)).dump() + ", this one writes " +
                         std::to_string(kCheckpointVersion) +
                         "); run with --restart to discard it and start afresh");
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
      (void)part.at("start").get<int>();
      (void)part.at("algorithm").get<std::size_t>();
      if (!part.at("result").is_null()) (void)from_json(part.at("result"));
      if (!part.contains("state")) throw damaged("field 'partial': not a start under way");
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
                      {"version", kCheckpointVersion},
                      {"identity", checkpoint.identity},
                      {"starts", nlohmann::json::array()}};
  for (const auto& r : starts) c["starts"].push_back(to_json(r));
  if (!partial.is_null()) c["partial"] = partial;
  write_file_atomically(checkpoint.path, c.dump() + "\n");
}

nlohmann::json to_json(const StartPartial& p) {
  return {{"start", p.start}, {"algorithm", p.algorithm}, {"state", p.state}, {"result", p.result}};
}

StartPartial partial_from_json(const nlohmann::json& j) {
  return {j.at("start").get<int>(), j.at("algorithm").get<std::size_t>(), j.at("state"),
          j.at("result")};
}

std::string partial_text(const nlohmann::json& partial, const CalibrationRunSettings* s) {
  if (partial.is_null()) return "";
  const StartPartial p = partial_from_json(partial);
  std::string where = "algorithm " + std::to_string(p.algorithm + 1);
  if (s) {
    const OptimizerSequence algorithms = optimization_method(s->method).build(*s);
    if (p.algorithm < algorithms.size())
      where = p.state.is_null() ? algorithms[p.algorithm]->label()
                                : algorithms[p.algorithm]->describe_state(p.state);
  } else if (p.state.is_object() && p.state.contains("state")) {
    where = "CMA-ES evaluation " + std::to_string(p.state["state"].value("evaluations", 0L));
  } else if (!p.result.is_null()) {
    where = "its LM polish";
  }
  return "start " + std::to_string(p.start + 1) + " at " + where;
}

}  // namespace

std::string checkpoint_summary(const CalibrationCheckpoint& c) {
  std::string out;
  if (!c.finished.empty())
    out =
        std::to_string(c.finished.size()) + " finished start" + (c.finished.size() == 1 ? "" : "s");
  if (c.partial.is_object()) out += (out.empty() ? "" : " and ") + partial_text(c.partial, nullptr);
  return out;
}

CalibrationRun run_calibration(const ReferenceMuscleObjective& p, const CalibrationRunSettings& s,
                               const CalibrationCheckpoint& checkpoint,
                               const std::atomic<bool>& stop, ProgressMode progress) {
  CalibrationRun run;
  const FastMuscleObjective fast(p.data());
  const MuscleOptimizerAdaptor problem(fast, p.data().setup);
  const OptimizerSequence algorithms = optimization_method(s.method).build(s);
  const EarlyProblem early = early_problem(p.data(), fast, algorithms);
  run.starts = checkpoint.finished;
  if (static_cast<int>(run.starts.size()) > s.starts) run.starts.resize(s.starts);
  run.resumed_from = static_cast<int>(run.starts.size());
  // The start under way when the checkpoint was written, if it is the next one.
  nlohmann::json partial;
  if (checkpoint.partial.is_object() &&
      checkpoint.partial.value("start", -1) == static_cast<int>(run.starts.size()))
    partial = checkpoint.partial;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = static_cast<int>(run.starts.size()); k < s.starts; ++k) {
    if (stop) {
      run.interrupted = true;
      write_checkpoint(checkpoint, run.starts, partial);  // what was read is kept as it was
      break;
    }
    const StartContext c{stop, progress,
                         "start " + std::to_string(k + 1) + "/" + std::to_string(s.starts),
                         early.problem.get()};
    // An interrupted algorithm keeps its state (CMA-ES) or starts again (the others), after the
    // results of the algorithms before it: the rerun continues where this one stopped.
    const std::optional<StartPartial> resume =
        partial.is_null() ? std::nullopt : std::optional<StartPartial>(partial_from_json(partial));
    std::optional<StartPartial> stopped;
    StartResult r = run_start(problem, s, algorithms, k, c, resume ? &*resume : nullptr, stopped);
    if (stopped) {
      run.interrupted = true;  // the finished starts are kept, and where this one stood
      const nlohmann::json now = to_json(*stopped);
      write_checkpoint(checkpoint, run.starts, now);
      run.interrupted_partial = partial_text(now, &s);
      break;
    }
    partial = nullptr;
    run.starts.push_back(std::move(r));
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

std::string start_checkpoint_path(const std::string& folder, int start) {
  char name[32];
  std::snprintf(name, sizeof name, "start-%05d.json", start);
  return (std::filesystem::path(folder) / name).string();
}

CalibrationRun run_calibration_distributed(const ReferenceMuscleObjective& p,
                                           const CalibrationRunSettings& s,
                                           const std::string& folder,
                                           const nlohmann::json& identity,
                                           const StartDistribution& d,
                                           const std::atomic<bool>& stop, ProgressMode progress) {
  const FastMuscleObjective fast(p.data());
  const MuscleOptimizerAdaptor problem(fast, p.data().setup);
  const OptimizerSequence algorithms = optimization_method(s.method).build(s);
  const EarlyProblem early = early_problem(p.data(), fast, algorithms);
  // What this process sends the others: its finished starts, how many were read back, whether it
  // stopped and where, or its error.
  nlohmann::json mine = {{"starts", nlohmann::json::array()},
                         {"resumed", 0},
                         {"interrupted", false},
                         {"partial", ""},
                         {"error", ""}};
  try {
    if (!folder.empty()) std::filesystem::create_directories(folder);
    for (int k = d.rank(); k < s.starts; k += d.size()) {
      const std::string path = folder.empty() ? "" : start_checkpoint_path(folder, k);
      const CalibrationCheckpoint c = read_calibration_checkpoint(path, identity);
      if (!c.finished.empty()) {
        if (c.finished.size() != 1 || c.finished[0].start != k)
          throw InputError(path, 0,
                           "holds another start than " + std::to_string(k) +
                               "; run with --restart to discard the checkpoints");
        mine["starts"].push_back(to_json(c.finished[0]));
        mine["resumed"] = mine["resumed"].get<int>() + 1;
        continue;
      }
      if (stop) {
        mine["interrupted"] = true;
        break;
      }
      std::optional<StartPartial> resume;
      if (c.partial.is_object() && c.partial.value("start", -1) == k)
        resume = partial_from_json(c.partial);
      const StartContext ctx{stop, progress,
                             "start " + std::to_string(k + 1) + "/" + std::to_string(s.starts) +
                                 " (" + d.label() + ")",
                             early.problem.get()};
      std::optional<StartPartial> stopped;
      const StartResult r =
          run_start(problem, s, algorithms, k, ctx, resume ? &*resume : nullptr, stopped);
      CalibrationCheckpoint one{path, identity, {}, nullptr};
      if (stopped) {
        const nlohmann::json now = to_json(*stopped);
        write_checkpoint(one, {}, now);
        mine["interrupted"] = true;
        mine["partial"] = partial_text(now, &s);
        break;
      }
      write_checkpoint(one, {r}, nullptr);
      mine["starts"].push_back(to_json(r));
    }
  } catch (const std::exception& e) {
    mine["error"] = e.what();
  }
  CalibrationRun run;
  std::vector<std::string> errors, partials;
  const std::vector<std::string> all = d.all_gather(mine.dump());
  for (std::size_t r = 0; r < all.size(); ++r) {
    const nlohmann::json j = nlohmann::json::parse(all[r]);
    const std::string who = "rank " + std::to_string(r) + "/" + std::to_string(all.size());
    if (!j["error"].get<std::string>().empty())
      errors.push_back(who + ": " + j["error"].get<std::string>());
    if (j["interrupted"].get<bool>()) run.interrupted = true;
    if (!j["partial"].get<std::string>().empty())
      partials.push_back(j["partial"].get<std::string>());
    run.resumed_from += j["resumed"].get<int>();
    for (const auto& st : j["starts"]) run.starts.push_back(from_json(st));
  }
  if (!errors.empty()) {
    std::string text = errors.front();
    for (std::size_t k = 1; k < errors.size(); ++k) text += "; " + errors[k];
    throw DistributedRunError(text);
  }
  std::sort(run.starts.begin(), run.starts.end(),
            [](const StartResult& a, const StartResult& b) { return a.start < b.start; });
  for (const std::string& t : partials)
    run.interrupted_partial += (run.interrupted_partial.empty() ? "" : ", ") + t;
  if (run.interrupted) return run;
  for (std::size_t i = 1; i < run.starts.size(); ++i)
    if (better(run.starts[i].best, run.starts[run.best].best)) run.best = i;
  return run;
}

}  // namespace axo::ident
