#include "axo/ident/muscle/muscle_prior.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"

namespace axo::ident {

MusclePrior muscle_prior(const std::vector<runtime::MuscleRuntimeConfig>& configs,
                         const MuscleModelSetup& setup) {
  if (configs.empty()) throw std::invalid_argument("muscle_prior: no pack to make a prior from");
  std::vector<std::vector<double>> xs;
  for (const auto& c : configs) xs.push_back(encode(c, setup));
  const std::vector<double> lo = setup.vector_bounds(setup.lower),
                            hi = setup.vector_bounds(setup.upper);
  MusclePrior p;
  const double n = static_cast<double>(xs.size());
  for (std::size_t d = 0; d < lo.size(); ++d) {
    double mean = 0;
    for (const auto& x : xs) mean += x[d] / n;
    double var = 0;
    for (const auto& x : xs) var += (x[d] - mean) * (x[d] - mean);
    const double sd = xs.size() > 1 ? std::sqrt(var / (n - 1)) : 0.0;
    const double range = hi[d] - lo[d];
    p.mean.push_back(std::clamp(mean, lo[d], hi[d]));
    p.spread.push_back(std::clamp(sd, 0.2 * range, 0.5 * range));
  }
  return p;
}

MusclePrior muscle_prior_from_packs(const std::vector<std::string>& paths,
                                    const MuscleModelSetup& setup) {
  std::vector<runtime::MuscleRuntimeConfig> configs;
  for (const std::string& path : paths) {
    const auto c = runtime::load_muscle_pack(read_pack_file(path), path, runtime::offline_study());
    for (models::Muscle m : setup.muscles) {
      const bool has =
          std::any_of(c->muscles.begin(), c->muscles.end(),
                      [&](const runtime::MuscleChannel& ch) { return ch.spec.muscle == m; });
      if (!has)
        throw InputError(path, 0,
                         std::string("a prior pack must hold every muscle of the model: no ") +
                             models::to_string(m));
    }
    configs.push_back(*c);
  }
  return muscle_prior(configs, setup);
}

}  // namespace axo::ident
