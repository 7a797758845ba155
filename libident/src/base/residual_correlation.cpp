#include "axo/ident/base/residual_correlation.hpp"

#include <algorithm>
#include <stdexcept>

namespace axo::ident {

ResidualCorrelation residual_correlation(std::span<const double> residuals,
                                         std::span<const std::size_t> record_sizes,
                                         std::size_t stride) {
  if (stride == 0) throw std::invalid_argument("residual_correlation: stride must be at least 1");
  ResidualCorrelation out;
  double lagged = 0.0;
  std::size_t offset = 0;
  for (std::size_t n : record_sizes) {
    if (offset + n > residuals.size())
      throw std::invalid_argument("residual_correlation: record sizes exceed the residuals");
    const double* r = residuals.data() + offset;
    for (std::size_t k = 0; k < n; ++k) {
      out.sum_of_squares += r[k] * r[k];
      if (k >= stride) lagged += r[k] * r[k - stride];
    }
    offset += n;
  }
  const double rho =
      out.sum_of_squares > 0 ? std::clamp(lagged / out.sum_of_squares, -0.999, 0.999) : 0.0;
  out.lag1_autocorrelation = rho;
  out.variance_inflation = std::max(1.0, (1 + rho) / (1 - rho));
  return out;
}

}  // namespace axo::ident
