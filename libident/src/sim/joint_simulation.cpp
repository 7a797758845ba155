#include "axo/ident/sim/joint_simulation.hpp"

#include <stdexcept>

#include "axo/models/driver_velocity_filter.hpp"

namespace axo::ident {

namespace {

void check_inputs(const std::vector<double>& time_s, const std::vector<double>& u) {
  if (time_s.size() != u.size())
    throw std::invalid_argument("simulate: time and input sizes differ");
  if (time_s.empty()) throw std::invalid_argument("simulate: no samples");
  for (std::size_t k = 1; k < time_s.size(); ++k)
    if (!(time_s[k] > time_s[k - 1]))
      throw std::invalid_argument("simulate: sample times must increase");
}

}  // namespace

JointTrajectory simulate_joint(const models::JointMotor<double>& joint,
                               const std::vector<double>& time_s,
                               const std::vector<double>& current_A, double omega0_rad_s,
                               double angle0_rad, const JointSimulationOptions& options) {
  check_inputs(time_s, current_A);
  const std::size_t n = time_s.size();
  const double tau_f = models::driver_velocity_filter_time_constant_s();
  const double N = joint.gear_ratio;
  JointTrajectory out;
  out.omega_motor_rad_s.resize(n);
  out.omega_filtered_rad_s.resize(n);
  out.angle_joint_rad.resize(n);
  out.omega_motor_rad_s[0] = omega0_rad_s;
  out.omega_filtered_rad_s[0] = omega0_rad_s;
  out.angle_joint_rad[0] = angle0_rad;

  if (options.integrator.kind == IntegratorKind::forward_euler) {
    double w = omega0_rad_s, y = omega0_rad_s, th = angle0_rad;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double h = time_s[k + 1] - time_s[k];
      const double w_next = w + h * models::joint_acceleration_motor_side(joint, current_A[k], w);
      y = models::driver_velocity_filter_step_foh(y, w, w_next, h, tau_f);
      th += h * w / N;
      w = w_next;
      out.omega_motor_rad_s[k + 1] = w;
      out.omega_filtered_rad_s[k + 1] = y;
      out.angle_joint_rad[k + 1] = th;
    }
    return out;
  }

  // State: motor speed, filtered speed, joint angle.
  std::size_t k = 0;
  auto rhs = [&](double t, const double* x, double* dx) {
    const double i =
        hold_value(options.hold, t, time_s[k], time_s[k + 1], current_A[k], current_A[k + 1]);
    dx[0] = models::joint_acceleration_motor_side(joint, i, x[0]);
    dx[1] = models::driver_velocity_filter_derivative(x[1], x[0], tau_f);
    dx[2] = x[0] / N;
  };
  CvodesIntegrator ode(3, rhs, options.integrator);
  double x[3] = {omega0_rad_s, omega0_rad_s, angle0_rad};
  ode.reset(time_s[0], x);
  for (k = 0; k + 1 < n; ++k) {
    // A zero-order hold jumps at every sample: restart the multistep method there.
    if (k > 0 && options.hold == InputHold::zero_order) ode.reset(time_s[k], x);
    ode.advance(time_s[k + 1], x);
    out.omega_motor_rad_s[k + 1] = x[0];
    out.omega_filtered_rad_s[k + 1] = x[1];
    out.angle_joint_rad[k + 1] = x[2];
  }
  return out;
}

}  // namespace axo::ident
