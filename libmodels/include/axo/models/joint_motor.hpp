// One joint on the bench: motor, harmonic drive and friction, in a horizontal plane
// (`docs/reference/model.md#one-joint-motor-gear-and-friction`, thesis eq. 6.12):
//
//   J dw/dt = k_t i_a - tau_f,m(w)
//
// w is the motor-side speed, J the motor-side inertia (an input, never fitted), i_a the measured
// armature current. The joint angle is theta = theta_m / N.
#pragma once

#include "axo/models/friction.hpp"

namespace axo::models {

enum class JointId { shoulder = 0, elbow = 1 };

inline const char* to_string(JointId j) { return j == JointId::shoulder ? "shoulder" : "elbow"; }

/// Parameters of one joint's motor and gear, motor side unless a name says otherwise.
template <class T = double>
struct JointMotor {
  T inertia_motor_side_kg_m2{};  ///< J (rotor + gearbox, optionally the reflected link)
  T torque_constant_Nm_per_A{};  ///< k_t
  MotorFriction<T> friction{};   ///< b, tau_c, sigma (motor side)
  double gear_ratio{50.0};       ///< N: theta_m = N theta
};

/// dw/dt [rad/s^2] of the single-joint model.
template <class T>
T joint_acceleration_motor_side(const JointMotor<T>& p, const T& current_A,
                                const T& omega_motor_rad_s) {
  return (p.torque_constant_Nm_per_A * current_A -
          friction_torque_motor_side_Nm(p.friction, omega_motor_rad_s)) /
         p.inertia_motor_side_kg_m2;
}

}  // namespace axo::models
