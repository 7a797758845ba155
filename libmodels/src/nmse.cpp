#include "axo/models/nmse.hpp"

namespace axo::models {

double nmse_fitness_pooled(const std::vector<std::span<const double>>& measured,
                           const std::vector<std::span<const double>>& modelled) {
  if (measured.size() != modelled.size())
    throw std::invalid_argument("nmse: " + std::to_string(measured.size()) +
                                " measured records but " + std::to_string(modelled.size()) +
                                " modelled");
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t r = 0; r < measured.size(); ++r) {
    if (measured[r].size() != modelled[r].size())
      throw std::invalid_argument("nmse: record " + std::to_string(r) + " has " +
                                  std::to_string(measured[r].size()) + " measured but " +
                                  std::to_string(modelled[r].size()) + " modelled samples");
    for (double x : measured[r]) sum += x;
    count += measured[r].size();
  }
  if (count == 0) throw std::invalid_argument("nmse: no samples");
  const double mean = sum / static_cast<double>(count);
  double err = 0.0, var = 0.0;
  for (std::size_t r = 0; r < measured.size(); ++r) {
    for (std::size_t k = 0; k < measured[r].size(); ++k) {
      const double e = measured[r][k] - modelled[r][k];
      const double d = measured[r][k] - mean;
      err += e * e;
      var += d * d;
    }
  }
  if (!(var > 0.0)) throw std::invalid_argument("nmse: the measurement is constant");
  return 1.0 - err / var;
}

double nmse_fitness(std::span<const double> measured, std::span<const double> modelled) {
  return nmse_fitness_pooled({measured}, {modelled});
}

}  // namespace axo::models
