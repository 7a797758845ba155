#include "axo/ident/sim/arm_simulation.hpp"

#include <stdexcept>

namespace axo::ident {

namespace {

using models::Vec2;

Vec2<double> acceleration(const models::ArmModel<double>& arm, const double* x,
                          const std::array<double, 2>& i) {
  return models::arm_acceleration(arm, Vec2<double>(x[0], x[1]), Vec2<double>(x[2], x[3]),
                                  Vec2<double>(i[0], i[1]));
}

ArmState to_state(const double* x) { return {{x[0], x[1]}, {x[2], x[3]}}; }

/// Integrates one interval [t0, t1] with the input function u(t); Euler uses u(t0) only.
template <class Input>
void step(const models::ArmModel<double>& arm, CvodesIntegrator* ode, IntegratorKind kind,
          double t0, double t1, double* x, Input&& u) {
  if (kind == IntegratorKind::forward_euler) {
    const double h = t1 - t0;
    const Vec2<double> a = acceleration(arm, x, u(t0));
    x[0] += h * x[2];
    x[1] += h * x[3];
    x[2] += h * a(0);
    x[3] += h * a(1);
    return;
  }
  ode->advance(t1, x);
}

}  // namespace

ArmTrajectory simulate_arm(const models::ArmModel<double>& arm, const std::vector<double>& time_s,
                           const std::vector<std::array<double, 2>>& current_A,
                           const ArmState& initial, const ArmSimulationOptions& options) {
  if (time_s.size() != current_A.size())
    throw std::invalid_argument("simulate_arm: time and current sizes differ");
  if (time_s.empty()) throw std::invalid_argument("simulate_arm: no samples");
  const std::size_t n = time_s.size();
  ArmTrajectory out;
  out.time_s = time_s;
  out.current_A = current_A;
  out.state.resize(n);
  out.state[0] = initial;
  double x[4] = {initial.theta_rad[0], initial.theta_rad[1], initial.dtheta_rad_s[0],
                 initial.dtheta_rad_s[1]};
  std::size_t k = 0;
  auto u = [&](double t) -> std::array<double, 2> {
    return {
        hold_value(options.hold, t, time_s[k], time_s[k + 1], current_A[k][0], current_A[k + 1][0]),
        hold_value(options.hold, t, time_s[k], time_s[k + 1], current_A[k][1],
                   current_A[k + 1][1])};
  };
  auto rhs = [&](double t, const double* y, double* dy) {
    const Vec2<double> a = acceleration(arm, y, u(t));
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = a(0);
    dy[3] = a(1);
  };
  CvodesIntegrator ode(4, rhs, options.integrator);
  const bool accurate = options.integrator.kind == IntegratorKind::cvodes;
  if (accurate) ode.reset(time_s[0], x);
  for (k = 0; k + 1 < n; ++k) {
    if (!(time_s[k + 1] > time_s[k]))
      throw std::invalid_argument("simulate_arm: sample times must increase");
    if (accurate && k > 0 && options.hold == InputHold::zero_order) ode.reset(time_s[k], x);
    step(arm, &ode, options.integrator.kind, time_s[k], time_s[k + 1], x, u);
    out.state[k + 1] = to_state(x);
  }
  return out;
}

ArmTrajectory simulate_arm_closed_loop(const models::ArmModel<double>& arm, double t0_s,
                                       double tick_s, std::size_t ticks, const ArmState& initial,
                                       const ArmController& controller,
                                       const IntegratorOptions& integrator) {
  if (!(tick_s > 0)) throw std::invalid_argument("simulate_arm_closed_loop: tick must be > 0");
  if (!controller) throw std::invalid_argument("simulate_arm_closed_loop: no controller");
  ArmTrajectory out;
  out.time_s.reserve(ticks + 1);
  out.state.reserve(ticks + 1);
  out.current_A.reserve(ticks + 1);
  double x[4] = {initial.theta_rad[0], initial.theta_rad[1], initial.dtheta_rad_s[0],
                 initial.dtheta_rad_s[1]};
  std::array<double, 2> held{};
  auto rhs = [&](double, const double* y, double* dy) {
    const Vec2<double> a = acceleration(arm, y, held);
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = a(0);
    dy[3] = a(1);
  };
  CvodesIntegrator ode(4, rhs, integrator);
  for (std::size_t k = 0; k <= ticks; ++k) {
    const double t = t0_s + static_cast<double>(k) * tick_s;
    const ArmState s = to_state(x);
    held = controller(t, s);
    out.time_s.push_back(t);
    out.state.push_back(s);
    out.current_A.push_back(held);
    if (k == ticks) break;
    if (integrator.kind == IntegratorKind::cvodes) ode.reset(t, x);  // the held current jumps
    step(arm, &ode, integrator.kind, t, t + tick_s, x, [&](double) { return held; });
  }
  return out;
}

}  // namespace axo::ident
