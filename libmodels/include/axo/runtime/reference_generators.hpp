// Reference generators of the on-arm controller (`docs/reference/model.md#the-on-arm-controller`,
// thesis 12.26-12.27, 14.4-14.5).
//
// - BangBangJerkTrajectory: the test trajectory, jerk +J on [0, T/4], -J on [T/4, 3T/4], +J on
//   [3T/4, T] with J = 32 (theta_f - theta_i) / T^3; rest-to-rest.
// - Admittance: dtheta_d = A(s) tau_h with A(s) = gain / (s + pole) (thesis: 10 / (s + 10)
//   rad/(N m s)), discretised exactly for a held input at the controller tick; the position
//   reference is theta_d(k) = theta_meas(k) + T_c dtheta_d(k) (thesis 14.5).
#pragma once

#include <cmath>

namespace axo::runtime {

struct ReferenceSample {
  double theta_rad{}, dtheta_rad_s{}, ddtheta_rad_s2{};
};

class BangBangJerkTrajectory {
 public:
  /// Throws std::invalid_argument unless duration_s > 0 and the angles are finite.
  BangBangJerkTrajectory(double theta_initial_rad, double theta_final_rad, double duration_s);
  ReferenceSample at(double t_s) const noexcept;
  double duration_s() const noexcept { return T_; }

 private:
  double th0_, th1_, T_, jerk_;
};

class Admittance {
 public:
  /// Throws std::invalid_argument unless tick_s, gain and pole are positive and finite.
  Admittance(double tick_s, double gain = 10.0, double pole_rad_s = 10.0);
  /// One controller tick with the human torque tau_h [N m]; returns dtheta_d [rad/s].
  double step(double human_torque_Nm) noexcept;
  double velocity_rad_s() const noexcept { return v_; }
  void reset() noexcept { v_ = 0.0; }

 private:
  double a_, b_, v_{0.0};
};

}  // namespace axo::runtime
