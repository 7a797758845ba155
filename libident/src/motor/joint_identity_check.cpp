#include "axo/ident/motor/joint_identity_check.hpp"

#include <cmath>
#include <cstdio>

#include "axo/ident/motor/arm_refit.hpp"
#include "axo/models/reference_values.hpp"

namespace axo::ident {

namespace {

struct Signature {
  double accel_per_A;  ///< k_t / J [rad/s^2 per A], motor side
  double coulomb_A;    ///< tau_c / k_t [A]
};

Signature signature(const models::JointMotor<double>& m) {
  return {m.torque_constant_Nm_per_A / m.inertia_motor_side_kg_m2,
          m.friction.coulomb_Nm / m.torque_constant_Nm_per_A};
}

double distance(const Signature& a, const Signature& b) {
  return std::abs(std::log(a.accel_per_A / b.accel_per_A)) +
         std::abs(std::log(a.coulomb_A / b.coulomb_A));
}

}  // namespace

std::optional<std::string> joint_mismatch(models::JointId claimed,
                                          const models::JointMotor<double>& fitted) {
  const models::JointId other =
      claimed == models::JointId::shoulder ? models::JointId::elbow : models::JointId::shoulder;
  const Signature f = signature(fitted);
  const Signature own = signature(models::reference::joint_motor(claimed));
  const Signature alt = signature(models::reference::joint_motor(other));
  if (!(distance(f, alt) < distance(f, own))) return std::nullopt;
  // Far from both: say so too (a fit on too little data, or a log that is not a bench test).
  const bool far = distance(f, alt) > std::log(2.0);
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "these logs look like the %s's, not the %s's: the fit gives k_t/J = %.0f "
                "rad/s^2 per A and a Coulomb current tau_c/k_t = %.2f A, against %.0f and %.2f "
                "for the %s and %.0f and %.2f for the %s (thesis Tables 6.2, 6.3)%s; give --joint "
                "%s, or --skip-joint-check if this joint really is different",
                models::to_string(other), models::to_string(claimed), f.accel_per_A, f.coulomb_A,
                alt.accel_per_A, alt.coulomb_A, models::to_string(other), own.accel_per_A,
                own.coulomb_A, models::to_string(claimed),
                far ? ", though far from either: check the logs and the fit's NMSE" : "",
                models::to_string(other));
  return std::string(buf);
}

std::optional<std::string> swapped_pair(const ArmFitRecord& r) {
  double mean[2] = {0, 0};
  for (const auto& i : r.current_A)
    for (int j = 0; j < 2; ++j) mean[j] += i[j];
  for (double& m : mean) m /= static_cast<double>(r.current_A.size());
  if (std::abs(mean[0]) >= std::abs(mean[1])) return std::nullopt;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "the pair looks swapped: the first log (given as the shoulder's) has a mean "
                "current of %.3f A, the second (the elbow's) %.3f A, but the shoulder carries the "
                "arm's weight and has the larger mean current; give SHOULDER_LOG:ELBOW_LOG (in "
                "the lab's both/ logs motor2 is the shoulder)",
                mean[0], mean[1]);
  return std::string(buf);
}

}  // namespace axo::ident
