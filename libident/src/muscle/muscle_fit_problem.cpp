#include "axo/ident/muscle/muscle_fit_problem.hpp"

#include "axo/models/hill_parameter_table.hpp"

namespace axo::ident {

std::vector<std::string> muscle_parameter_names(const MuscleModelSetup& setup) {
  std::vector<std::string> out;
  for (models::Muscle m : setup.muscles)
    for (const models::HillParameterInfo& f : models::kHillParameterTable)
      out.push_back(std::string(models::to_string(m)) + "." + f.name);
  return out;
}

MuscleFitProblem::MuscleFitProblem(const MuscleObjective& objective, const MuscleModelSetup& setup)
    : objective_(objective), setup_(setup) {}

void MuscleFitProblem::evaluate_population(const std::vector<std::vector<double>>& x,
                                           std::vector<Evaluation>& out, int threads) const {
  std::vector<const double*> p;
  for (const auto& xi : x) p.push_back(xi.data());
  out.resize(x.size());
  objective_.evaluate_population(p, out.data(), threads);
}

std::vector<double> MuscleFitProblem::lower() const { return setup_.vector_bounds(setup_.lower); }

std::vector<double> MuscleFitProblem::upper() const { return setup_.vector_bounds(setup_.upper); }

std::vector<std::string> MuscleFitProblem::parameter_names() const {
  return muscle_parameter_names(setup_);
}

bool MuscleFitProblem::held(std::size_t j) const {
  return j % models::kHillParameterCount == models::hill_index(0, models::HillParameter::d);
}

std::vector<std::size_t> MuscleFitProblem::record_sizes() const {
  std::vector<std::size_t> sizes;
  for (const auto& e : objective_.exercises())
    if (e.fit) sizes.push_back(e.torque_Nm.size());
  return sizes;
}

}  // namespace axo::ident
