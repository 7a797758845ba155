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
#include "muscle/calibration_internals.hpp"

namespace axo::ident {

using namespace detail;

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

}  // namespace axo::ident
