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
#include "axo/ident/io/output_guard.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"
#include "axo/ident/optim/least_squares_polish.hpp"
#include "muscle/calibration_internals.hpp"

namespace axo::ident {

namespace detail {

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

}  // namespace detail

using namespace detail;

nlohmann::json calibration_identity(const CalibrationRunSettings& s, const std::string& model,
                                    bool thesis_emg_mode, const nlohmann::json& configuration,
                                    const std::vector<models::PackInput>& input_files) {
  // In the order the files are read (the manifest, its exercises' files as it lists them, the
  // configuration, the priors), matched by content: the same data reached by another path or
  // copied to another folder is the same calibration. The path is kept for the messages only.
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : input_files) inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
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
  const std::size_t n0 = in0.is_array() ? in0.size() : 0, n1 = in1.is_array() ? in1.size() : 0;
  for (std::size_t k = 0; k < std::min(n0, n1); ++k)
    if (in0[k].value("sha256", "") != in1[k].value("sha256", ""))
      out.push_back("input file " + in1[k].value("path", std::string("?")) +
                    " changed since the checkpoint (its SHA-256 differs from that of " +
                    in0[k].value("path", std::string("?")) + " then)");
  for (std::size_t k = n1; k < n0; ++k)
    out.push_back("input file " + in0[k].value("path", std::string("?")) +
                  " of the checkpointed run is not an input now");
  for (std::size_t k = n0; k < n1; ++k)
    out.push_back("input file " + in1[k].value("path", std::string("?")) +
                  " was not an input of the checkpointed run");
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

CalibrationCheckpoint read_calibration_checkpoint(const std::string& path,
                                                  const nlohmann::json& identity) {
  CalibrationCheckpoint out{path, identity, {}, nullptr};
  if (path.empty() || !std::filesystem::exists(path)) return out;
  // --restart removes only what is a checkpoint (output_guard.hpp): advised only for one.
  const auto damaged = [&](const std::string& why) {
    return InputError(path, 0,
                      "not a readable calibration checkpoint (" + why + "); " +
                          (is_calibration_checkpoint(path)
                               ? "run with --restart to discard it and start afresh"
                               : "this file is no checkpoint of this tool and is left as it is: "
                                 "choose another --checkpoint"));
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

std::string number_text(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// Throws the checkpoint's refusal: what is wrong, and that it is not used.
[[noreturn]] void refuse_state(const std::string& path, const std::string& what) {
  throw InputError(path, 0,
                   what +
                       ": the checkpoint was edited or damaged and is not used; run with "
                       "--restart to discard it and start afresh");
}

/// One start's point and objective: finite, the problem's size, within its bounds.
void check_start(const std::string& path, const StartResult& r, const LeastSquaresProblem& p,
                 const std::vector<double>& lo, const std::vector<double>& hi) {
  const std::string where = "start " + std::to_string(r.start + 1);
  if (r.x.size() != p.dimension())
    refuse_state(path, where + " has " + std::to_string(r.x.size()) + " parameter values, the " +
                           "model " + std::to_string(p.dimension()));
  const std::vector<std::string> names = p.parameter_names();
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const std::string name = k < names.size() ? names[k] : "x[" + std::to_string(k) + "]";
    if (!std::isfinite(r.x[k])) refuse_state(path, where + ": " + name + " is not finite");
    const double slack = 1e-9 * std::max(1.0, std::abs(hi[k] - lo[k]));
    if (r.x[k] < lo[k] - slack || r.x[k] > hi[k] + slack)
      refuse_state(path, where + ": " + name + " = " + number_text(r.x[k]) +
                             " is outside its bounds [" + number_text(lo[k]) + ", " +
                             number_text(hi[k]) + "]");
  }
  // An objective may be infinite (a start that found no feasible point), never NaN.
  if (std::isnan(r.best.objective) || std::isnan(r.best.violation) || r.best.violation < 0)
    refuse_state(path, where + ": its objective is not a number");
}

/// Every number in `j` (objects and arrays walked) finite; nulls (infinities) are allowed.
bool all_finite(const nlohmann::json& j) {
  if (j.is_number()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object())
    for (const auto& v : j)
      if (!all_finite(v)) return false;
  return true;
}

}  // namespace

void check_resumed_state(const CalibrationCheckpoint& c, const LeastSquaresProblem& problem,
                         double relative_tolerance) {
  const std::vector<double> lo = problem.lower(), hi = problem.upper();
  for (const auto& r : c.finished) check_start(c.path, r, problem, lo, hi);
  if (c.partial.is_object()) {
    if (!c.partial["result"].is_null())
      check_start(c.path, from_json(c.partial["result"]), problem, lo, hi);
    if (!all_finite(c.partial["state"]))
      refuse_state(c.path, "the state of start " +
                               std::to_string(c.partial.value("start", -1) + 1) +
                               " under way holds a number that is not finite");
  }
  if (c.finished.empty()) return;
  std::size_t b = 0;
  for (std::size_t k = 1; k < c.finished.size(); ++k)
    if (better(c.finished[k].best, c.finished[b].best)) b = k;
  const StartResult& best = c.finished[b];
  const double* x = best.x.data();
  Evaluation e;
  problem.evaluate(&x, 1, &e);
  const double recorded = best.best.objective;
  const bool same =
      e.objective == recorded || std::abs(e.objective - recorded) <=
                                     relative_tolerance * std::max(std::abs(e.objective), 1e-300);
  if (!same)
    refuse_state(c.path, "start " + std::to_string(best.start + 1) + " records the objective " +
                             number_text(recorded) + " N^2 m^2, its point gives " +
                             number_text(e.objective));
}

std::string checkpoint_summary(const CalibrationCheckpoint& c) {
  std::string out;
  if (!c.finished.empty())
    out =
        std::to_string(c.finished.size()) + " finished start" + (c.finished.size() == 1 ? "" : "s");
  if (c.partial.is_object()) out += (out.empty() ? "" : " and ") + partial_text(c.partial, nullptr);
  return out;
}

std::string start_checkpoint_path(const std::string& folder, int start) {
  char name[32];
  std::snprintf(name, sizeof name, "start-%05d.json", start);
  return (std::filesystem::path(folder) / name).string();
}

}  // namespace axo::ident
