// The two-joint AXO-arm: a planar two-link manipulator with motors behind harmonic drives
// (`docs/reference/model.md#the-two-joint-arm`, thesis ch. 4-5 and 7, eq. 5.41-5.42).
//
//   B(theta) theta'' = N tau_m - n(theta, theta'),   tau_m = k_t i_a
//   B(theta)          = J_m N^2 + M(theta)
//   n(theta, theta')  = V(theta, theta') + G(theta) + N tau_f,m(N theta')
//
// Index 0 is the shoulder, 1 the elbow. Gravity acts along the base x axis, which points down, so
// theta = 0 is the arm hanging. Friction is evaluated at the MOTOR speed N theta' and reflected by
// N (`docs/reference/model.md#thesis-inconsistencies`, erratum 1: the authors' simulation used the
// joint speed; that variant is offered only to reproduce their figures).
//
// Every function is templated on the scalar so Ceres' Jet types can flow through a fit.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "axo/models/joint_motor.hpp"

namespace axo::models {

/// Geometry and mass of one link (never fitted, so plain doubles).
struct Link {
  double length_m{};           ///< a_i, joint i to joint i+1
  double mass_kg{};            ///< m_i
  double com_distance_m{};     ///< c_i, joint i to the centre of mass along the link
  double inertia_com_kg_m2{};  ///< I_i about the centre of mass, around z
};

struct ArmLinks {
  std::array<Link, 2> link{};
  double gravity_m_s2{9.816};
};

/// Where the friction of each motor is evaluated.
enum class FrictionSpeed {
  motor,  ///< N theta' (`docs/reference/model.md#the-two-joint-arm`, thesis 5.41): the model
  joint_erratum,  ///< theta' (the authors' simulation code,
                  ///< `docs/reference/model.md#thesis-inconsistencies`.1): for contrast only
};

template <class T = double>
struct ArmModel {
  ArmLinks links{};
  std::array<JointMotor<T>, 2> joints{};  ///< motor side: J_m, k_t, friction, gear ratio N
  FrictionSpeed friction_speed{FrictionSpeed::motor};
};

template <class T>
using Vec2 = Eigen::Matrix<T, 2, 1>;
template <class T>
using Mat2 = Eigen::Matrix<T, 2, 2>;

/// Link inertia matrix M(theta) [kg m^2].
template <class T>
Mat2<T> link_mass_matrix(const ArmLinks& L, const Vec2<T>& theta) {
  using std::cos;
  const Link& l0 = L.link[0];
  const Link& l1 = L.link[1];
  const T c1 = cos(theta(1));
  Mat2<T> M;
  M(0, 0) = T(l0.inertia_com_kg_m2 + l1.inertia_com_kg_m2 +
              l0.mass_kg * l0.com_distance_m * l0.com_distance_m) +
            T(l1.mass_kg) * (T(l0.length_m * l0.length_m + l1.com_distance_m * l1.com_distance_m) +
                             T(2.0 * l0.length_m * l1.com_distance_m) * c1);
  M(0, 1) = T(l1.inertia_com_kg_m2) + T(l1.mass_kg) * (T(l1.com_distance_m * l1.com_distance_m) +
                                                       T(l0.length_m * l1.com_distance_m) * c1);
  M(1, 0) = M(0, 1);
  M(1, 1) = T(l1.inertia_com_kg_m2 + l1.mass_kg * l1.com_distance_m * l1.com_distance_m);
  return M;
}

/// Coriolis and centrifugal torques V(theta, theta') [N m].
template <class T>
Vec2<T> coriolis_centrifugal_Nm(const ArmLinks& L, const Vec2<T>& theta, const Vec2<T>& dtheta) {
  using std::sin;
  const T h = T(L.link[1].mass_kg * L.link[0].length_m * L.link[1].com_distance_m) * sin(theta(1));
  Vec2<T> V;
  V(0) = -h * (T(2) * dtheta(0) * dtheta(1) + dtheta(1) * dtheta(1));
  V(1) = h * dtheta(0) * dtheta(0);
  return V;
}

/// Gravity torques G(theta) [N m].
template <class T>
Vec2<T> gravity_torque_Nm(const ArmLinks& L, const Vec2<T>& theta) {
  using std::sin;
  const Link& l0 = L.link[0];
  const Link& l1 = L.link[1];
  const T s01 = sin(theta(0) + theta(1));
  Vec2<T> G;
  G(0) = T(L.gravity_m_s2) *
         (T(l0.mass_kg * l0.com_distance_m + l1.mass_kg * l0.length_m) * sin(theta(0)) +
          T(l1.mass_kg * l1.com_distance_m) * s01);
  G(1) = T(L.gravity_m_s2 * l1.mass_kg * l1.com_distance_m) * s01;
  return G;
}

/// Potential energy whose gradient is G [J] (zero with both links pointing up is not used: zero
/// at theta where the cosines vanish; only differences matter).
template <class T>
T gravity_potential_J(const ArmLinks& L, const Vec2<T>& theta) {
  using std::cos;
  const Link& l0 = L.link[0];
  const Link& l1 = L.link[1];
  return -T(L.gravity_m_s2) *
         (T(l0.mass_kg * l0.com_distance_m + l1.mass_kg * l0.length_m) * cos(theta(0)) +
          T(l1.mass_kg * l1.com_distance_m) * cos(theta(0) + theta(1)));
}

/// B(theta) = J_m N^2 + M(theta): the inertia seen at the joints, rotors included [kg m^2].
template <class T>
Mat2<T> arm_inertia_matrix(const ArmModel<T>& a, const Vec2<T>& theta) {
  Mat2<T> B = link_mass_matrix(a.links, theta);
  for (int j = 0; j < 2; ++j) {
    const double N = a.joints[j].gear_ratio;
    B(j, j) += a.joints[j].inertia_motor_side_kg_m2 * T(N * N);
  }
  return B;
}

/// Friction torque at the joints: N tau_f,m(N theta') (or the erratum's speed) [N m].
template <class T>
Vec2<T> friction_joint_side_Nm(const ArmModel<T>& a, const Vec2<T>& dtheta) {
  Vec2<T> F;
  for (int j = 0; j < 2; ++j) {
    const double N = a.joints[j].gear_ratio;
    const T w = a.friction_speed == FrictionSpeed::motor ? T(N) * dtheta(j) : dtheta(j);
    F(j) = T(N) * friction_torque_motor_side_Nm(a.joints[j].friction, w);
  }
  return F;
}

/// n(theta, theta') = V + G + friction [N m].
template <class T>
Vec2<T> arm_bias_Nm(const ArmModel<T>& a, const Vec2<T>& theta, const Vec2<T>& dtheta) {
  return coriolis_centrifugal_Nm(a.links, theta, dtheta) + gravity_torque_Nm(a.links, theta) +
         friction_joint_side_Nm(a, dtheta);
}

/// Joint torque the motors deliver for armature currents i: N k_t i [N m].
template <class T>
Vec2<T> motor_torque_joint_side_Nm(const ArmModel<T>& a, const Vec2<T>& current_A) {
  Vec2<T> tau;
  for (int j = 0; j < 2; ++j)
    tau(j) = T(a.joints[j].gear_ratio) * a.joints[j].torque_constant_Nm_per_A * current_A(j);
  return tau;
}

/// Solves the symmetric 2x2 system B x = r in closed form (B is positive definite).
template <class T>
Vec2<T> solve_2x2(const Mat2<T>& B, const Vec2<T>& r) {
  const T det = B(0, 0) * B(1, 1) - B(0, 1) * B(1, 0);
  Vec2<T> x;
  x(0) = (B(1, 1) * r(0) - B(0, 1) * r(1)) / det;
  x(1) = (B(0, 0) * r(1) - B(1, 0) * r(0)) / det;
  return x;
}

/// Forward dynamics: theta'' for armature currents i [rad/s^2].
template <class T>
Vec2<T> arm_acceleration(const ArmModel<T>& a, const Vec2<T>& theta, const Vec2<T>& dtheta,
                         const Vec2<T>& current_A) {
  return solve_2x2(arm_inertia_matrix(a, theta), Vec2<T>(motor_torque_joint_side_Nm(a, current_A) -
                                                         arm_bias_Nm(a, theta, dtheta)));
}

/// Inverse dynamics: the joint torque N tau_m that produces theta'' [N m].
template <class T>
Vec2<T> arm_inverse_dynamics_Nm(const ArmModel<T>& a, const Vec2<T>& theta, const Vec2<T>& dtheta,
                                const Vec2<T>& ddtheta) {
  return arm_inertia_matrix(a, theta) * ddtheta + arm_bias_Nm(a, theta, dtheta);
}

/// Mechanical energy: kinetic (links and rotors) plus gravitational potential [J].
template <class T>
T arm_energy_J(const ArmModel<T>& a, const Vec2<T>& theta, const Vec2<T>& dtheta) {
  return T(0.5) * dtheta.dot(arm_inertia_matrix(a, theta) * dtheta) +
         gravity_potential_J(a.links, theta);
}

}  // namespace axo::models
