#include "axo/ident/muscle/muscle_optimizer_adaptor.hpp"

#include <stdexcept>
#include <string>

#include "axo/models/hill_parameter_table.hpp"

namespace axo::ident {

std::vector<std::string> muscle_parameter_names(const MuscleModelSetup& setup) {
  std::vector<std::string> out;
  for (models::Muscle m : setup.muscles)
    for (const models::HillParameterInfo& f : models::kHillParameterTable)
      out.push_back(std::string(models::to_string(m)) + "." + f.name);
  return out;
}

MuscleOptimizerAdaptor::MuscleOptimizerAdaptor(const FastMuscleObjective& objective,
                                               const MuscleModelSetup& setup, ForceHandling forces)
    : objective_(objective), setup_(setup), forces_(forces) {
  const std::vector<double> lo = lower(), hi = upper();
  for (std::size_t m = 0; m < objective_.muscles(); ++m) {
    force_lower_.push_back(lo[models::hill_index(m, models::HillParameter::F_CEmax)]);
    force_upper_.push_back(hi[models::hill_index(m, models::HillParameter::F_CEmax)]);
  }
}

void MuscleOptimizerAdaptor::evaluate(const double* const* x, std::size_t count,
                                      Evaluation* out) const {
  if (forces_ == ForceHandling::as_given) return objective_.evaluate(x, count, out);
  std::vector<double> F(count * objective_.muscles());
  objective_.evaluate_projected_population(std::vector<const double*>(x, x + count),
                                           force_lower_.data(), force_upper_.data(), out, F.data(),
                                           1);
}

void MuscleOptimizerAdaptor::evaluate_population(const std::vector<std::vector<double>>& x,
                                                 std::vector<Evaluation>& out, int threads) const {
  std::vector<const double*> p;
  for (const auto& xi : x) p.push_back(xi.data());
  out.resize(x.size());
  if (forces_ == ForceHandling::as_given)
    return objective_.evaluate_population(p, out.data(), threads);
  std::vector<double> F(x.size() * objective_.muscles());
  objective_.evaluate_projected_population(p, force_lower_.data(), force_upper_.data(), out.data(),
                                           F.data(), threads);
}

void MuscleOptimizerAdaptor::complete(std::vector<double>& x) const {
  if (x.size() != dimension())
    throw std::invalid_argument("MuscleOptimizerAdaptor::complete: x has " +
                                std::to_string(x.size()) + " values, expected " +
                                std::to_string(dimension()));
  if (forces_ == ForceHandling::as_given) return;
  std::vector<double> F(objective_.muscles());
  Evaluation e;
  objective_.evaluate_projected_population({x.data()}, force_lower_.data(), force_upper_.data(), &e,
                                           F.data(), 1);
  for (std::size_t m = 0; m < F.size(); ++m)
    x[models::hill_index(m, models::HillParameter::F_CEmax)] = F[m];
}

bool MuscleOptimizerAdaptor::recombine_blocks(const std::vector<std::vector<double>>& points,
                                              int threads, std::vector<double>& x,
                                              Evaluation& e) const {
  std::vector<const double*> feasible;
  for (const auto& p : points) {
    if (p.size() != dimension())
      throw std::invalid_argument("MuscleOptimizerAdaptor::recombine_blocks: a point has " +
                                  std::to_string(p.size()) + " values, expected " +
                                  std::to_string(dimension()));
    if (objective_.violation(p.data()) <= 0) feasible.push_back(p.data());
  }
  if (feasible.size() < 2) return false;
  const FastMuscleObjective::MuscleCombination c = objective_.best_muscle_combination(
      feasible, force_lower_.data(), force_upper_.data(), threads);
  x.assign(dimension(), 0.0);
  for (std::size_t m = 0; m < objective_.muscles(); ++m) {
    const double* block = feasible[c.from[m]] + models::hill_index(m, models::HillParameter::C1);
    std::copy(
        block, block + models::kHillParameterCount,
        x.begin() + static_cast<std::ptrdiff_t>(models::hill_index(m, models::HillParameter::C1)));
    x[models::hill_index(m, models::HillParameter::F_CEmax)] = c.forces[m];
  }
  const double* p = x.data();
  evaluate(&p, 1, &e);
  return true;
}

std::vector<double> MuscleOptimizerAdaptor::lower() const {
  return setup_.vector_bounds(setup_.lower);
}

std::vector<double> MuscleOptimizerAdaptor::upper() const {
  return setup_.vector_bounds(setup_.upper);
}

std::vector<std::string> MuscleOptimizerAdaptor::parameter_names() const {
  return muscle_parameter_names(setup_);
}

bool MuscleOptimizerAdaptor::held(std::size_t j) const {
  return j % models::kHillParameterCount == models::hill_index(0, models::HillParameter::d);
}

std::vector<std::size_t> MuscleOptimizerAdaptor::record_sizes() const {
  return objective_.fit_record_sizes();
}

}  // namespace axo::ident
