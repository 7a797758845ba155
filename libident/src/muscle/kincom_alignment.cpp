#include "axo/ident/muscle/kincom_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace axo::ident {

namespace {

/// Pearson correlation of x[offset .. offset + y.size()) with y.
double correlation(const std::vector<double>& x, std::size_t offset, const std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double a = x[offset + k], b = y[k];
    sx += a;
    sy += b;
    sxx += a * a;
    syy += b * b;
    sxy += a * b;
  }
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  if (!(vx > 0) || !(vy > 0)) return 0.0;
  return (sxy - sx * sy / n) / std::sqrt(vx * vy);
}

/// The forearm accelerometer's gravity along and across the forearm on the grid
/// reference_s + j / rate, j < m, by linear interpolation.
void imu_features(const MyoImuLog& imu, double reference_s, double rate, std::size_t m,
                  std::vector<double>& along, std::vector<double>& across) {
  along.resize(m);
  across.resize(m);
  std::size_t i = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double t = reference_s + static_cast<double>(j) / rate;
    while (i + 2 < imu.size() && imu.time_s[i + 1] < t) ++i;
    const double t0 = imu.time_s[i], t1 = imu.time_s[i + 1];
    const double w = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
    const auto& a = imu.accel_m_s2[i];
    const auto& b = imu.accel_m_s2[i + 1];
    const double ax = a[0] + w * (b[0] - a[0]);
    const double ay = a[1] + w * (b[1] - a[1]), az = a[2] + w * (b[2] - a[2]);
    along[j] = ax;
    across[j] = std::hypot(ay, az);
  }
}

/// The best local peak of the score at least `excl` lags from `best` (-2 and `best` for none).
std::pair<double, std::size_t> next_peak(const std::vector<double>& score, std::size_t best,
                                         long excl) {
  const std::size_t lags = score.size();
  double next = -2.0;
  std::size_t next_at = best;
  for (std::size_t L = 0; L < lags; ++L) {
    if (std::abs(static_cast<long>(L) - static_cast<long>(best)) < excl) continue;
    const bool local =
        (L == 0 || score[L] >= score[L - 1]) && (L + 1 == lags || score[L] >= score[L + 1]);
    if (local && score[L] > next) {
      next = score[L];
      next_at = L;
    }
  }
  return {next, next_at};
}

}  // namespace

Alignment align_kincom_to_imu(const KinComExport& kc, const MyoImuLog& imu, double reference_s,
                              const std::string& exercise, const AlignmentOptions& opt) {
  const double rate = kc.sample_rate_Hz;
  const std::size_t n = kc.size();
  auto fail = [&](const std::string& why) {
    throw AlignmentError("exercise '" + exercise + "': cannot align the Kin-Com record (" + why +
                         "); set its offset_s in the session manifest");
  };
  if (n < 10 || imu.size() < 10) fail("too few samples");
  const double span = imu.time_s.back() - reference_s;
  const std::size_t m = static_cast<std::size_t>(std::floor(span * rate)) + 1;
  if (m < n + 1) fail("the IMU record is shorter than the Kin-Com record");
  std::vector<double> along, across;
  imu_features(imu, reference_s, rate, m, along, across);
  std::vector<double> kc_along(n), kc_across(n);
  for (std::size_t k = 0; k < n; ++k) {
    kc_along[k] = -std::cos(kc.angle_rad[k]);
    kc_across[k] = std::abs(std::sin(kc.angle_rad[k]));
  }
  const std::size_t lags = m - n + 1;
  std::vector<double> score(lags);
  for (std::size_t L = 0; L < lags; ++L)
    score[L] =
        0.5 * (std::abs(correlation(along, L, kc_along)) + correlation(across, L, kc_across));
  std::size_t best = 0;
  for (std::size_t L = 1; L < lags; ++L)
    if (score[L] > score[best]) best = L;
  const auto [next, next_at] =
      next_peak(score, best, static_cast<long>(std::lround(opt.exclusion_s * rate)));
  double frac = 0.0;
  if (best > 0 && best + 1 < lags) {
    const double a = score[best - 1], b = score[best], c = score[best + 1];
    const double den = a - 2 * b + c;
    if (den < 0) frac = 0.5 * (a - c) / den;
  }
  Alignment out;
  out.offset_s = (static_cast<double>(best) + frac) / rate;
  out.peak = score[best];
  out.margin = next > -2.0 ? score[best] - next : score[best] + 1.0;
  out.next_offset_s = static_cast<double>(next_at) / rate;
  char buf[200];
  if (out.peak < opt.min_peak) {
    std::snprintf(buf, sizeof buf, "peak correlation %.3f below %.3f", out.peak, opt.min_peak);
    fail(buf);
  }
  if (out.margin < opt.min_margin) {
    std::snprintf(buf, sizeof buf, "ambiguous: peak %.4f at %.2f s, next %.4f at %.2f s", out.peak,
                  out.offset_s, next, out.next_offset_s);
    fail(buf);
  }
  return out;
}

}  // namespace axo::ident
