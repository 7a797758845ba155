#include "axo/arm/trajectory_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unsupported/Eigen/Splines>

#include "axo/runtime/safety_limits.hpp"

namespace axo::arm {

// The spline through (u_k, theta_k) with u = (t - t0) / (t_end - t0) in [0, 1].
struct JointTrajectory::Spline {
  Eigen::Spline<double, 2> s;
  double t0, span;
};

const char* to_string(Interpolation i) {
  return i == Interpolation::monotone ? "monotone" : "spline";
}

namespace {

/// The shape-preserving slopes of PCHIP for one joint's waypoints (x strictly increasing).
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), delta(n - 1), d(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    delta[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) return {delta[0], delta[0]};
  auto sign = [](double v) { return (v > 0) - (v < 0); };
  // Interior: zero at a turn or a flat stretch, else the weighted harmonic mean of the secants.
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (sign(delta[k - 1]) * sign(delta[k]) <= 0) continue;
    const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
    d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
  }
  // Ends: the one-sided three-point slope, kept to the secant's sign and to 3x the secant.
  auto end_slope = [&](double h0, double h1, double d0, double d1) {
    double e = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (sign(e) != sign(d0))
      e = 0;
    else if (sign(d0) != sign(d1) && std::abs(e) > 3 * std::abs(d0))
      e = 3 * d0;
    return e;
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

}  // namespace

JointTrajectory::JointTrajectory(std::vector<double> time_s,
                                 std::vector<std::array<double, 2>> theta_rad,
                                 Interpolation interpolation)
    : time_(std::move(time_s)), theta_(std::move(theta_rad)), interpolation_(interpolation) {
  if (time_.size() < 2 || time_.size() != theta_.size())
    throw std::invalid_argument(
        "JointTrajectory: needs at least two waypoints, one angle pair each");
  for (std::size_t k = 1; k < time_.size(); ++k)
    if (!(time_[k] > time_[k - 1]))
      throw std::invalid_argument("JointTrajectory: time must increase strictly");
  if (interpolation_ == Interpolation::monotone) {
    slope_.resize(time_.size());
    for (int j = 0; j < 2; ++j) {
      std::vector<double> y(time_.size());
      for (std::size_t k = 0; k < y.size(); ++k) y[k] = theta_[k][j];
      const std::vector<double> d = pchip_slopes(time_, y);
      for (std::size_t k = 0; k < y.size(); ++k) slope_[k][j] = d[k];
    }
    return;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(time_.size());
  Eigen::Matrix<double, 2, Eigen::Dynamic> pts(2, n);
  Eigen::RowVectorXd u(n);
  const double t0 = time_.front(), span = time_.back() - time_.front();
  for (Eigen::Index k = 0; k < n; ++k) {
    pts(0, k) = theta_[static_cast<std::size_t>(k)][0];
    pts(1, k) = theta_[static_cast<std::size_t>(k)][1];
    u(k) = (time_[static_cast<std::size_t>(k)] - t0) / span;
  }
  const int degree = static_cast<int>(std::min<Eigen::Index>(3, n - 1));
  spline_ = std::make_unique<Spline>(Spline{
      Eigen::SplineFitting<Eigen::Spline<double, 2>>::Interpolate(pts, degree, u), t0, span});
}

JointTrajectory::~JointTrajectory() = default;
JointTrajectory::JointTrajectory(JointTrajectory&&) noexcept = default;
JointTrajectory& JointTrajectory::operator=(JointTrajectory&&) noexcept = default;

std::array<runtime::ReferenceSample, 2> JointTrajectory::at(double t) const noexcept {
  std::array<runtime::ReferenceSample, 2> r{};
  if (!(t > time_.front())) {
    for (int j = 0; j < 2; ++j) r[j].theta_rad = theta_.front()[j];
    return r;
  }
  if (t >= time_.back()) {
    for (int j = 0; j < 2; ++j) r[j].theta_rad = theta_.back()[j];
    return r;
  }
  if (interpolation_ == Interpolation::monotone) {
    // The segment [t_k, t_k+1] holding t, and the cubic Hermite basis on it.
    const auto it = std::upper_bound(time_.begin(), time_.end(), t);
    const std::size_t k = static_cast<std::size_t>(it - time_.begin()) - 1;
    const double h = time_[k + 1] - time_[k], s = (t - time_[k]) / h;
    const double s2 = s * s, s3 = s2 * s;
    for (int j = 0; j < 2; ++j) {
      const double y0 = theta_[k][j], y1 = theta_[k + 1][j];
      const double m0 = slope_[k][j] * h, m1 = slope_[k + 1][j] * h;
      // y0 + h01 (y1 - y0) + h10 m0 + h11 m1 (h00 = 1 - h01): a flat segment is exactly flat.
      r[j].theta_rad =
          y0 + (-2 * s3 + 3 * s2) * (y1 - y0) + (s3 - 2 * s2 + s) * m0 + (s3 - s2) * m1;
      r[j].dtheta_rad_s = ((6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 +
                           (-6 * s2 + 6 * s) * y1 + (3 * s2 - 2 * s) * m1) /
                          h;
      r[j].ddtheta_rad_s2 =
          ((12 * s - 6) * y0 + (6 * s - 4) * m0 + (-12 * s + 6) * y1 + (6 * s - 2) * m1) / (h * h);
    }
    return r;
  }
  const double u = (t - spline_->t0) / spline_->span;
  // Derivatives beyond the spline's degree are zero, and Eigen must not be asked for them (with
  // two or three waypoints the spline is of degree 1 or 2; the fuzzer found the overflow).
  const int order = std::min(2, static_cast<int>(spline_->s.degree()));
  const auto d = spline_->s.derivatives(u, order);  // 2 x (order + 1): value, d/du, d2/du2
  for (int j = 0; j < 2; ++j) {
    r[j].theta_rad = d(j, 0);
    r[j].dtheta_rad_s = d(j, 1) / spline_->span;
    r[j].ddtheta_rad_s2 = order >= 2 ? d(j, 2) / (spline_->span * spline_->span) : 0.0;
  }
  return r;
}

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
  return s.substr(b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

JointTrajectory read_trajectory_file(const std::string& path, Interpolation interpolation) {
  std::ifstream in(path);
  if (!in) throw TrajectoryError(path + ": cannot open");
  auto fail = [&](long line, const std::string& why) -> TrajectoryError {
    return TrajectoryError(path + ":" + std::to_string(line) + ": " + why);
  };
  std::string line;
  long n = 0;
  int col[3] = {-1, -1, -1};
  const char* names[3] = {"time_s", "shoulder_rad", "elbow_rad"};
  std::vector<double> t;
  std::vector<std::array<double, 2>> th;
  std::size_t fields = 0;
  while (std::getline(in, line)) {
    ++n;
    line = trim(line);
    if (n == 1) {
      const auto h = split(line);
      fields = h.size();
      for (std::size_t i = 0; i < h.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (h[i] == names[k]) col[k] = static_cast<int>(i);
      for (int k = 0; k < 3; ++k)
        if (col[k] < 0)
          throw fail(n, std::string("header lacks column '") + names[k] +
                            "' (expected time_s,shoulder_rad,elbow_rad)");
      continue;
    }
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != fields)
      throw fail(
          n, "expected " + std::to_string(fields) + " fields, found " + std::to_string(f.size()));
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const std::string& s = f[static_cast<std::size_t>(col[k])];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v[k]);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw fail(n, std::string("column '") + names[k] + "': '" + s + "' is not a number");
      if (!std::isfinite(v[k])) throw fail(n, std::string("column '") + names[k] + "': not finite");
    }
    if (!t.empty() && !(v[0] > t.back()))
      throw fail(n, "time_s " + f[static_cast<std::size_t>(col[0])] + " does not increase");
    for (int j = 0; j < 2; ++j) {
      const auto& L = runtime::kSafetyLimits[j];
      if (v[1 + j] < L.min_angle_rad || v[1 + j] > L.max_angle_rad)
        throw fail(n, std::string(names[1 + j]) + " " + f[static_cast<std::size_t>(col[1 + j])] +
                          " is outside the joint's range of motion [" +
                          std::to_string(L.min_angle_rad) + ", " + std::to_string(L.max_angle_rad) +
                          "] rad");
    }
    t.push_back(v[0]);
    th.push_back({v[1], v[2]});
  }
  if (n == 0) throw fail(1, "empty file (expected the header time_s,shoulder_rad,elbow_rad)");
  if (t.size() < 2) throw fail(n, "needs at least two waypoints");
  return JointTrajectory(std::move(t), std::move(th), interpolation);
}

std::string bang_bang_jerk_trajectory_text(const std::array<double, 2>& shoulder_rad,
                                           const std::array<double, 2>& elbow_rad,
                                           double duration_s, double rate_Hz) {
  const runtime::BangBangJerkTrajectory s(shoulder_rad[0], shoulder_rad[1], duration_s),
      e(elbow_rad[0], elbow_rad[1], duration_s);
  std::string text = std::string(kTrajectoryColumns) + "\n";
  const long n = std::lround(duration_s * rate_Hz);
  char buf[96];
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate_Hz;
    // The last row is the end point exactly (the generator's value there is rounding away).
    const double sh = k == n ? shoulder_rad[1] : s.at(t).theta_rad;
    const double el = k == n ? elbow_rad[1] : e.at(t).theta_rad;
    std::snprintf(buf, sizeof buf, "%.4f,%.9f,%.9f\n", t, sh, el);
    text += buf;
  }
  return text;
}

}  // namespace axo::arm
