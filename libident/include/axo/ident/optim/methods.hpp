// The optimization methods a user can name (axo-fit-muscle --optimizer, axo-bench): one table,
// each entry a name, a description, its default number of starts and how to build its sequence of
// algorithms (optimizer.hpp) from the settings. Adding an optimizer is one new algorithm file and
// one line in this table (src/optim/methods.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "axo/ident/optim/cma_es.hpp"
#include "axo/ident/optim/optimizer.hpp"
#include "axo/ident/optim/particle_swarm.hpp"

namespace axo::ident {

/// The algorithms' settings a user can change; each algorithm reads its own.
struct OptimizerSettings {
  PsoSettings pso{};           ///< PaGMO's defaults; seed and threads are set per start
  CmaEsSettings cmaes{};       ///< seed and threads are set per start
  long evaluations{2000};      ///< the budget of the methods counted in evaluations (NLopt)
  int polish_iterations{100};  ///< Levenberg-Marquardt iterations per start
  /// cmaes-lm: LM iterations on each CMA-ES restart's best before the polish goes on from the
  /// best of them (0: only from the CMA-ES's best)
  int polish_screen_iterations{0};
  /// cmaes-lm: after the screening, the best recombination of the screened candidates block by
  /// block (LeastSquaresProblem::recombine_blocks: muscle by muscle) may start the polish instead.
  bool polish_recombination{false};
};

using OptimizerSequence = std::vector<std::unique_ptr<Optimizer>>;

struct OptimizationMethod {
  const char* name;
  const char* description;
  int default_starts;  ///< the thesis's 200 for global-only methods, 1 for polished ones
  std::function<OptimizerSequence(const OptimizerSettings&)> build;
};

/// The table, in the order the help lists it; the first is the default.
const std::vector<OptimizationMethod>& optimization_methods();

/// The entry named `name`; throws std::invalid_argument listing the names.
const OptimizationMethod& optimization_method(const std::string& name);

/// "cmaes-lm, pso-lm, pso or nlopt".
std::string optimization_method_names();

}  // namespace axo::ident
