// The multistart over an MPI job (Open MPI, `libopenmpi-dev`): the StartDistribution of this
// process's rank in MPI_COMM_WORLD. Built into axo::ident_mpi only when CMake finds MPI; the
// single-process path does not depend on it.
//
// MPI is initialised by `MpiStartDistribution` (once per process, threads funnelled: only the
// calling thread talks MPI, the worker pool never does) and finalised when it is destroyed. A
// process waiting for the others in a collective sleeps between polls instead of spinning, so a
// finished rank leaves its core to the ranks still working beside it.
#pragma once

#include "axo/ident/run/start_distribution.hpp"

namespace axo::ident {

/// True when this process was started by an MPI launcher (mpirun, mpiexec, srun): the
/// environment holds a rank (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK).
bool launched_by_mpi();

class MpiStartDistribution final : public StartDistribution {
 public:
  MpiStartDistribution(int* argc, char*** argv);
  ~MpiStartDistribution() override;
  MpiStartDistribution(const MpiStartDistribution&) = delete;
  MpiStartDistribution& operator=(const MpiStartDistribution&) = delete;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::string& mine) const override;
  void barrier() const override;
  void abort(int code) const override;

 private:
  int rank_{0}, size_{1};
};

}  // namespace axo::ident
