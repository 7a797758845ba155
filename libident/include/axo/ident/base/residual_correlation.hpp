// How much the residuals' serial correlation inflates a fit's variance: the one statistic every
// least-squares fit here scales its standard errors by.
//
// Residuals of a fit to sampled signals are rarely independent: what the model leaves out varies
// slowly, so neighbouring residuals share sign. For a lag-1 autocorrelation rho the variance of
// a mean (and, to first order, of a least-squares estimate) grows by (1 + rho) / (1 - rho) over
// the independent case (the AR(1) effective-sample-size correction). The correlation is pooled
// within records (never across the seam between two records); rho is clamped to [-0.999, 0.999]
// so the factor stays finite, and the factor is at least 1 (negative correlation is not taken
// as extra information).
#pragma once

#include <cstddef>
#include <span>

namespace axo::ident {

struct ResidualCorrelation {
  double sum_of_squares{};         ///< sum of r^2 over every record
  double lag1_autocorrelation{};   ///< pooled within records, clamped to [-0.999, 0.999]
  double variance_inflation{1.0};  ///< max(1, (1 + rho) / (1 - rho))
};

/// The residuals' pooled lag-1 autocorrelation and the variance inflation it implies.
/// `residuals` holds the records one after another, `record_sizes` their lengths (summing to at
/// most residuals.size()). `stride` is the distance between successive samples of one series
/// within a record: 1, or the number of series interleaved sample by sample (2 for the arm's two
/// joints), so that "lag 1" always means the same series' previous sample.
ResidualCorrelation residual_correlation(std::span<const double> residuals,
                                         std::span<const std::size_t> record_sizes,
                                         std::size_t stride = 1);

}  // namespace axo::ident
