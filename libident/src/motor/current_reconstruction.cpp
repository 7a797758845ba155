#include "axo/ident/motor/current_reconstruction.hpp"

#include <stdexcept>

#include "axo/models/current_monitor.hpp"

namespace axo::ident {

std::vector<double> current_rate_A_s(const std::vector<double>& t, const std::vector<double>& i) {
  if (t.size() != i.size()) throw std::invalid_argument("current_rate_A_s: sizes differ");
  const std::size_t n = t.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (i[1] - i[0]) / (t[1] - t[0]);
  d[n - 1] = (i[n - 1] - i[n - 2]) / (t[n - 1] - t[n - 2]);
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (i[k + 1] - i[k - 1]) / (t[k + 1] - t[k - 1]);
  return d;
}

std::vector<double> motor_current_A(const std::vector<double>& i, const std::vector<double>& rate,
                                    double tau) {
  if (i.size() != rate.size()) throw std::invalid_argument("motor_current_A: sizes differ");
  std::vector<double> out(i.size());
  for (std::size_t k = 0; k < i.size(); ++k)
    out[k] = models::motor_current_from_monitor(i[k], rate[k], tau);
  return out;
}

}  // namespace axo::ident
