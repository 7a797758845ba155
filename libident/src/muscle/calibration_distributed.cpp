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

namespace axo::ident {

using namespace detail;

namespace {

/// This process's starts (k mod K = rank), each from its own checkpoint file; what it sends the
/// others: its finished starts, how many were read back, whether it stopped and where, or its
/// error.
nlohmann::json run_own_starts(const MuscleOptimizerAdaptor& problem,
                              const CalibrationRunSettings& s, const OptimizerSequence& algorithms,
                              const EarlyProblem& early, const std::string& folder,
                              const nlohmann::json& identity, const StartDistribution& d,
                              const std::atomic<bool>& stop, ProgressMode progress) {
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
      check_resumed_state(c, problem);  // what was read back is checked before it is trusted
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
  return mine;
}

/// Every process's report gathered into the run, in start order; an error on any is thrown.
CalibrationRun gathered_run(const std::vector<std::string>& all) {
  CalibrationRun run;
  std::vector<std::string> errors, partials;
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
  return run;
}

}  // namespace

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
  const nlohmann::json mine =
      run_own_starts(problem, s, algorithms, early, folder, identity, d, stop, progress);
  CalibrationRun run = gathered_run(d.all_gather(mine.dump()));
  if (run.interrupted) return run;
  for (std::size_t i = 1; i < run.starts.size(); ++i)
    if (better(run.starts[i].best, run.starts[run.best].best)) run.best = i;
  return run;
}

}  // namespace axo::ident
