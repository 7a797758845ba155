#include "axo/arm/trajectory_check.hpp"

#include <cmath>
#include <cstdio>

#include "axo/runtime/safety_limits.hpp"

namespace axo::arm {

namespace {

constexpr const char* kJoint[2] = {"shoulder", "elbow"};

struct Checker {
  const TrajectoryLimits& lim;
  const std::string& source;

  [[noreturn]] void fail(double t, int j, const char* what, double value, const char* unit,
                         const char* bound, double limit) const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "at t = %.4f s the %s's reference %s %.6g %s %s %.6g %s", t,
                  kJoint[j], what, value, unit, bound, limit, unit);
    throw TrajectoryError(source + ": " + buf +
                          " (checked as played, before anything moved; limits: the joint range "
                          "less trajectory_limits.range_margin_deg, trajectory_limits in "
                          "configs/arm-link.json)");
  }

  void position(double t, int j, double theta) const {
    const auto& L = runtime::kSafetyLimits[j];
    const double lo = L.min_angle_rad + lim.range_margin_rad;
    const double hi = L.max_angle_rad - lim.range_margin_rad;
    constexpr double deg = 180.0 / 3.14159265358979323846;
    if (!(theta >= lo)) fail(t, j, "angle", theta * deg, "deg", "is below", lo * deg);
    if (!(theta <= hi)) fail(t, j, "angle", theta * deg, "deg", "is above", hi * deg);
  }
  void speed(double t, int j, double v) const {
    if (!(std::abs(v) <= lim.max_speed_rad_s[j]))
      fail(t, j, "speed", v, "rad/s", "exceeds", lim.max_speed_rad_s[j]);
  }
  void acceleration(double t, int j, double a) const {
    if (!(std::abs(a) <= lim.max_acceleration_rad_s2[j]))
      fail(t, j, "acceleration", a, "rad/s^2", "exceeds", lim.max_acceleration_rad_s2[j]);
  }
  void sample(double t, const std::array<runtime::ReferenceSample, 2>& r) const {
    for (int j = 0; j < 2; ++j) {
      position(t, j, r[j].theta_rad);
      speed(t, j, r[j].dtheta_rad_s);
      acceleration(t, j, r[j].ddtheta_rad_s2);
    }
  }
};

}  // namespace

void check_trajectory(const JointTrajectory& tr, const TrajectoryLimits& limits, double period_s,
                      const std::string& source) {
  const Checker c{limits, source};
  const auto& t = tr.waypoint_times_s();
  // Every tick as played (the loop asks for start + k period), and the last waypoint.
  const double span = tr.end_s() - tr.start_s();
  if (!(period_s > 0) || !(span <= kMaxTrajectoryDuration_s)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the trajectory lasts %.6g s: at most %.0f s is accepted", span,
                  kMaxTrajectoryDuration_s);
    throw TrajectoryError(source + ": " + buf);
  }
  const long ticks = static_cast<long>(std::ceil(span / period_s));
  for (long k = 0; k <= ticks; ++k) {
    const double tk = std::min(tr.start_s() + static_cast<double>(k) * period_s, tr.end_s());
    c.sample(tk, tr.at(tk));
  }
  if (tr.interpolation() != Interpolation::monotone) return;
  // Within each segment, in closed form: the Hermite cubic's position lies between the waypoints
  // (checked at the waypoints), its velocity is a quadratic (extreme at the ends or at its vertex)
  // and its acceleration linear (extreme at the ends, taken from inside the segment).
  const auto& y = tr.waypoints_rad();
  const auto& d = tr.waypoint_slopes_rad_s();
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const double h = t[k + 1] - t[k];
    for (int j = 0; j < 2; ++j) {
      c.position(t[k], j, y[k][j]);
      c.position(t[k + 1], j, y[k + 1][j]);
      const double delta = (y[k + 1][j] - y[k][j]) / h;
      // a(s) = (6 s - 4) m0 + (6 s - 2) m1 + (6 - 12 s)(y1 - y0), per h^2, with m = slope h.
      const double a0 = (-4 * d[k][j] - 2 * d[k + 1][j] + 6 * delta) / h;
      const double a1 = (2 * d[k][j] + 4 * d[k + 1][j] - 6 * delta) / h;
      c.acceleration(t[k], j, a0);
      c.acceleration(t[k + 1], j, a1);
      c.speed(t[k], j, d[k][j]);
      c.speed(t[k + 1], j, d[k + 1][j]);
      if ((a0 > 0) != (a1 > 0) && a0 != a1) {  // the velocity's vertex inside the segment
        const double s = a0 / (a0 - a1);
        c.speed(t[k] + s * h, j, d[k][j] + a0 * s * h / 2);
      }
    }
  }
}

}  // namespace axo::arm
