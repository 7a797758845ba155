// Progress of long work, as a person at a terminal or a CI log wants it: on a terminal one line,
// rewritten in place at most once a second, with what is done of the budget, the caller's status
// (say the best objective with its unit), the rate, the time elapsed and an estimate of the time
// left; in a log (not a terminal) a plain line each time another tenth of the budget is done (at
// most one a second, so work of a few seconds leaves only its caller's summary); nothing at all
// when quiet.
//
// A caller that shows progress elsewhere (the Python module) installs a progress sink: while it is
// installed every meter also hands it a ProgressEvent, the same figures the terminal line shows,
// at the terminal's rate (at most two a second per meter, the first when the meter is made),
// whatever its mode.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace axo::ident {

enum class ProgressMode { terminal, plain, quiet };

/// One update of a meter, as figures: what the terminal line says.
struct ProgressEvent {
  std::string task;                      ///< the phase: "start 1/4, CMA-ES"
  double done{}, budget{};               ///< in `units`
  std::string units;                     ///< "evaluations"
  std::string status;                    ///< the caller's status text
  std::optional<double> best_objective;  ///< when the caller gave one
  double rate_per_s{};                   ///< units per second so far
  double elapsed_s{};
  std::optional<double> remaining_s;  ///< estimated; unset before any rate or when done
  std::string text;                   ///< the line a terminal shows
};

using ProgressSink = std::function<void(const ProgressEvent&)>;

/// Installs `sink` (empty: none) for every meter of the process until replaced; returns the one
/// it replaces. Thread-safe; the sink is called on the meter's thread and must be too.
ProgressSink set_progress_sink(ProgressSink sink);

/// terminal when `fd` is a terminal, else plain; quiet when `quiet`.
ProgressMode progress_mode_for(int fd, bool quiet);

class ProgressMeter {
 public:
  /// `task` names the work ("start 1/1, CMA-ES"); `budget` is the total in `units` (say 5000
  /// evaluations). Throws std::invalid_argument when budget is not positive.
  ProgressMeter(std::string task, double budget, std::string units, ProgressMode mode,
                std::FILE* out = stderr);
  ~ProgressMeter();
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;

  /// `done` of the budget so far; `status` a short text shown after it; `best_objective` the
  /// figure the status shows, for the progress sink.
  void update(double done, const std::string& status,
              std::optional<double> best_objective = std::nullopt);
  /// A new total from now on (the work turned out smaller or larger); throws std::invalid_argument
  /// when it is not positive.
  void set_budget(double budget);
  /// Ends the terminal line (called by the destructor too).
  void finish();

  /// The line update() would show now (for tests and callers that print elsewhere).
  std::string line(double done, const std::string& status) const;

 private:
  std::string task_, units_;
  double budget_;
  ProgressMode mode_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_, last_event_;
  bool evented_{false};
  int tenths_shown_{0};
  bool drawn_{false};
};

}  // namespace axo::ident
