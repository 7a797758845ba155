// axo-bench calibration: our default muscle calibration against PaGMO's PSO (the thesis's
// settings) and CMA-ES on exactly our objective, plus the kernel's cost per (sample x muscle).
// A benchmark, not a test: it prints figures and writes them as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace axo::bench {

struct CalibrationBenchOptions {
  std::string session;  ///< a given session manifest; empty: the simulated wearers
  std::string json_out;
  std::string work{"build/bench-sessions"};  ///< folder for the generated sessions
  std::vector<std::string> models{"2-muscle", "4-muscle"};
  std::vector<std::string> wearers;  ///< only these wearers' cases; empty: all
  std::uint64_t seed{1};
  int threads{1};
  bool skip_pagmo{false}, pagmo_cmaes{false}, pagmo_only{false}, more{false};
  bool skip_prior{false}, skip_thesis{false}, skip_held_out{false};
  std::string pagmo_from;  ///< PaGMO's rows from an earlier --json report
};

/// Runs the cases, prints the table, the targets case by case and what each floor is made of;
/// returns the exit code.
int calibration_bench(const CalibrationBenchOptions& options);

}  // namespace axo::bench
