#include "axo/ident/sim/measurement_model.hpp"

#include <algorithm>
#include <cmath>

namespace axo::ident {

double micro(double v) { return std::round(v * 1e6) / 1e6 + 0.0; }  // + 0.0: no "-0"

double measure_angle_deg(const MeasurementModel& m, double angle_deg, RandomStream& rng) {
  const double code = std::round(angle_deg / m.angle_step_deg + m.angle_noise_steps * rng.normal());
  return micro(code * m.angle_step_deg);
}

double measure_velocity_rad_s(const MeasurementModel& m, double filtered_velocity,
                              RandomStream& rng) {
  double code = std::round(filtered_velocity / m.velocity_step_rad_s + m.velocity_zero_code +
                           m.velocity_noise_steps * rng.normal());
  code = std::clamp(code, 0.0, 1023.0);
  return micro((code - 511.5) * m.velocity_step_rad_s);
}

double measure_current_A(const MeasurementModel& m, double current_A, RandomStream& rng) {
  const double code =
      std::round(current_A / m.current_step_A + m.current_noise_steps * rng.normal());
  return micro(code * m.current_step_A);
}

std::vector<long> logger_clock_ms(const MeasurementModel& m, std::size_t rows, long start_ms,
                                  RandomStream& rng) {
  std::vector<long> t;
  t.reserve(rows);
  if (rows == 0) return t;
  t.push_back(start_ms);
  if (rows == 1) return t;
  t.push_back(start_ms + std::lround(1e3 * rng.uniform(m.first_gap_min_s, m.first_gap_max_s)));
  for (std::size_t k = 2; k < rows; ++k) {
    const double u = rng.uniform();
    long dt = 10;
    if (u < 0.01)
      dt = 8;
    else if (u < 0.12)
      dt = 9;
    else if (u < 0.79)
      dt = 10;
    else if (u < 0.99)
      dt = 11;
    else
      dt = 12 + static_cast<long>(rng.uniform() * 3.0);
    t.push_back(t.back() + dt);
  }
  return t;
}

}  // namespace axo::ident
