// Goodness of fit (`docs/reference/model.md#fit-metric`, thesis 3.1): MATLAB goodnessOfFit 'NMSE'
// in its fitness form
//
//   E = 1 - ||x - x_hat||^2 / ||x - mean(x)||^2
//
// x is the measurement. 1 is perfect, 0 is no better than the mean, unbounded below. The pooled
// figure concatenates records (one mean over all of them), it is not the mean of per-record E.
#pragma once

#include <span>
#include <stdexcept>
#include <vector>

namespace axo::models {

/// NMSE fitness of one record. Throws std::invalid_argument when the lengths differ, the record is
/// empty, or the measurement is constant (E undefined).
double nmse_fitness(std::span<const double> measured, std::span<const double> modelled);

/// NMSE fitness of several records concatenated.
double nmse_fitness_pooled(const std::vector<std::span<const double>>& measured,
                           const std::vector<std::span<const double>>& modelled);

}  // namespace axo::models
