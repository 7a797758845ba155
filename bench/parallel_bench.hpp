// axo-bench parallel: the persistent worker pool's efficiency on this machine.
#pragma once

#include <string>

namespace axo::bench {

struct ParallelBenchOptions {
  std::string work{"build/bench-sessions"};  ///< folder for the generated sessions
  int threads{2};                            ///< compared with one
  int repeats{3};  ///< whole calibrations timed this many times on each thread count
  std::string json_out;
};

/// A CMA-ES generation (24 candidates), the polish's Jacobian and a whole default calibration,
/// on 1 and on `threads` threads, on the bundled wearer and a thesis-protocol session; prints the
/// speedups and whether the results are bit-identical. Returns the exit code.
int parallel_bench(const ParallelBenchOptions& options);

}  // namespace axo::bench
