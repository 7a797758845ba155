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
