#include "axo/ident/optim/methods.hpp"

#include <stdexcept>

#include "axo/ident/optim/least_squares_polish.hpp"
#include "axo/ident/optim/nlopt_cobyla.hpp"

namespace axo::ident {

namespace {

template <class... Algorithms>
OptimizerSequence sequence(Algorithms... algorithms) {
  OptimizerSequence s;
  (s.push_back(std::make_unique<Algorithms>(std::move(algorithms))), ...);
  return s;
}

}  // namespace

const std::vector<OptimizationMethod>& optimization_methods() {
  // One line per method: name, description, default starts, its algorithms.
  static const std::vector<OptimizationMethod> table{
      {"cmaes-lm", "our CMA-ES, then Ceres LM polish", 1,
       [](const OptimizerSettings& s) {
         return sequence(CmaEsOptimizer(s.cmaes),
                         LevenbergMarquardt(s.polish_iterations, s.polish_screen_iterations,
                                            s.polish_recombination));
       }},
      {"pso-lm", "our PSO, then Ceres LM polish", 1,
       [](const OptimizerSettings& s) {
         return sequence(PsoOptimizer(s.pso), LevenbergMarquardt(s.polish_iterations));
       }},
      {"pso", "our PSO (PaGMO's default variant)", 200,
       [](const OptimizerSettings& s) { return sequence(PsoOptimizer(s.pso)); }},
      {"nlopt", "NLopt COBYLA", 200,
       [](const OptimizerSettings& s) { return sequence(NloptCobyla(s.evaluations)); }},
  };
  return table;
}

const OptimizationMethod& optimization_method(const std::string& name) {
  for (const OptimizationMethod& m : optimization_methods())
    if (name == m.name) return m;
  throw std::invalid_argument("optimizer '" + name + "': expected " + optimization_method_names());
}

std::string optimization_method_names() {
  const auto& t = optimization_methods();
  std::string out;
  for (std::size_t k = 0; k < t.size(); ++k)
    out += std::string(k == 0 ? "" : k + 1 == t.size() ? " or " : ", ") + t[k].name;
  return out;
}

}  // namespace axo::ident
