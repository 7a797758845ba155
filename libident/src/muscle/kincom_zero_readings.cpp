#include "axo/ident/muscle/kincom_zero_readings.hpp"

#include <stdexcept>
#include <string>

namespace axo::ident {

ZeroReadingSplit split_at_zero_readings(const FastMuscleObjective& objective,
                                        const std::vector<double>& x) {
  if (x.size() != objective.dimension())
    throw std::invalid_argument("split_at_zero_readings: x has " + std::to_string(x.size()) +
                                " values, the objective " + std::to_string(objective.dimension()));
  if (objective.violation(x.data()) > 0)
    throw std::invalid_argument("split_at_zero_readings: x is not a valid point");
  ZeroReadingSplit s;
  s.samples = objective.fit_samples();
  std::vector<double> r(s.samples);
  const double* xp = x.data();
  double* rp = r.data();
  objective.fit_residuals(&xp, 1, &rp);
  const std::vector<double> measured = objective.fit_measured_torque();
  double zero_sum = 0, read_sum = 0;
  for (std::size_t n = 0; n < s.samples; ++n) {
    const double sq = r[n] * r[n];
    if (measured[n] == 0.0) {
      zero_sum += sq;
      ++s.zero_samples;
    } else {
      read_sum += sq;
    }
  }
  const double N = static_cast<double>(s.samples);
  s.mse_Nm2 = (zero_sum + read_sum) / N;
  s.zero_part_Nm2 = zero_sum / N;
  const std::size_t read = s.samples - s.zero_samples;
  s.read_mse_Nm2 = read ? read_sum / static_cast<double>(read) : 0.0;
  return s;
}

}  // namespace axo::ident
