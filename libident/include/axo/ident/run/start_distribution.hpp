// Spreading a multistart over the processes of a job: which starts this process runs
// and how every process learns the others' results. One process (the default) runs every start
// and has nothing to exchange; under `mpirun -n K` (mpi_start_distribution.hpp, built only when
// Open MPI is installed) process r of K runs the starts k with k mod K = r. The assignment and
// each start's seed depend only on the start's index, so the gathered result, in start order, is
// the single process's.
#pragma once

#include <string>
#include <vector>

namespace axo::ident {

class StartDistribution {
 public:
  virtual ~StartDistribution() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  /// True when this process runs start `start`.
  bool runs(int start) const { return start % size() == rank(); }
  /// Every process's `mine`, in rank order, to every process (a collective: all must call it).
  virtual std::vector<std::string> all_gather(const std::string& mine) const { return {mine}; }
  /// Waits until every process has called it (a collective).
  virtual void barrier() const {}
  /// Ends every process of the job with `code` (an error only this process knows of, which the
  /// others may be waiting on); nothing for one process.
  virtual void abort(int /*code*/) const {}
  /// "rank 2/4" under a job, "" for one process (for messages).
  std::string label() const {
    return size() == 1 ? std::string()
                       : "rank " + std::to_string(rank()) + "/" + std::to_string(size());
  }
};

/// The one-process distribution.
inline const StartDistribution& single_process() {
  static const StartDistribution d;
  return d;
}

}  // namespace axo::ident
