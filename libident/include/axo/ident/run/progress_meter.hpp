// Progress of long work, as a person at a terminal or a CI log wants it: on a terminal one line,
// rewritten in place at most once a second, with what is done of the budget, the caller's status
// (say the best objective with its unit), the rate, the time elapsed and an estimate of the time
// left; in a log (not a terminal) a plain line each time another tenth of the budget is done (at
// most one a second, so work of a few seconds leaves only its caller's summary); nothing at all
// when quiet.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace axo::ident {

enum class ProgressMode { terminal, plain, quiet };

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

  /// `done` of the budget so far; `status` a short text shown after it.
  void update(double done, const std::string& status);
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
  std::chrono::steady_clock::time_point start_, last_;
  int tenths_shown_{0};
  bool drawn_{false};
};

}  // namespace axo::ident
