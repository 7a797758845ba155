// The AXO-arm's reference parameters (`docs/reference/model.md#reference-values`: thesis
// Tables 4.1, 6.2, 6.3, 7.2, 7.3).
//
// These are what the simulator uses when no pack is given and what tests compare identified values
// against. Motor-side values; J = I_m leaves the reflected link inertia out, as the thesis did.
#pragma once

#include "axo/models/arm_dynamics.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::models::reference {

inline constexpr double kGearRatio = 50.0;
inline constexpr double kGravity_m_s2 = 9.816;

/// Friction as a current (thesis Table 6.2).
inline FrictionCurrent<double> friction_current(JointId j) {
  return j == JointId::shoulder ? FrictionCurrent<double>{0.0030, 1.0245, 0.1383}
                                : FrictionCurrent<double>{0.0007, 0.5394, 0.0889};
}

/// Single-joint motor model (thesis Tables 6.3 and 7.2).
inline JointMotor<double> joint_motor(JointId j) {
  if (j == JointId::shoulder) return {1.492e-4, 0.0708, {194.69e-6, 0.066, 0.1383}, kGearRatio};
  return {0.463e-4, 0.0764, {44.05e-6, 0.0359, 0.0889}, kGearRatio};
}

/// Links (thesis Tables 4.1 and 7.2; a_0 = 0.330 m as in the thesis, the authors' code used 0.320).
inline ArmLinks arm_links() {
  ArmLinks L;
  L.link[0] = {0.330, 1.491, 0.096, 2.090e-2};
  L.link[1] = {0.227, 0.548, 0.138, 1.118e-3};
  L.gravity_m_s2 = kGravity_m_s2;
  return L;
}

/// The assembled arm with the single-joint friction (before the thesis's full-arm refit).
inline ArmModel<double> arm_model() {
  ArmModel<double> a;
  a.links = arm_links();
  a.joints = {joint_motor(JointId::shoulder), joint_motor(JointId::elbow)};
  return a;
}

/// Datasheet torque constants [N m/A] (the identified k_t came out at 55-65 % of these).
inline double datasheet_torque_constant(JointId j) {
  return j == JointId::shoulder ? 0.114 : 0.131;
}

}  // namespace axo::models::reference
