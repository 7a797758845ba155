// The simulated AXO-arm as a controller sees it: the two-joint dynamics of
// `docs/reference/model.md#the-two-joint-arm` (libmodels' arm_dynamics.hpp, integrated with CVODES)
// with what lies between the controller and the arm on the real machine:
//
// - the drivers' current: a first-order lag of the command (time constant `current_lag_s`; the
//   data README measures about 35 ms between command and logged current, 0 = ideal);
// - the velocity reading: the ESCON's 5 Hz "averaged speed" of the motor velocity
//   (driver_velocity_filter.hpp), integrated with the arm;
// - a load at the hand (a point mass at the end of the forearm) and a human torque at the elbow.
//
// The plant's true model may differ from the pack the controller runs (`with_mismatch`,
// `with_mass_scale`). ADC quantisation is the link's business (the simulated board encodes counts,
// sim_arm_link.hpp quantises to the same steps).
#pragma once

#include <array>
#include <memory>

#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/sim/cvodes_integrator.hpp"
#include "axo/models/arm_dynamics.hpp"

namespace axo::ident {

/// The forearm link with a point mass at its end (mass, centre of mass and inertia combined).
models::ArmLinks with_hand_load(models::ArmLinks links, double load_kg);
/// Every dynamic parameter x (1 + fraction): link masses and inertias, rotor inertias, viscous
/// and Coulomb friction (geometry and torque constants unchanged). fraction > -1.
models::ArmModel<double> with_mismatch(models::ArmModel<double> arm, double fraction);
/// The link masses and inertias x scale only.
models::ArmModel<double> with_mass_scale(models::ArmModel<double> arm, double scale);

struct ArmPlantOptions {
  double current_lag_s{0.0};
  IntegratorOptions integrator{};
};

class ArmPlant {
 public:
  ArmPlant(const models::ArmModel<double>& truth, const ArmState& initial,
           const ArmPlantOptions& options = {});
  ~ArmPlant();
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  /// Advances dt seconds with the current command held and a human torque at the elbow [N m].
  void step(double dt_s, const std::array<double, 2>& current_command_A, double human_elbow_Nm = 0);

  double time_s() const noexcept { return t_; }
  ArmState state() const noexcept;
  /// The armature current [A] (after the driver's lag).
  std::array<double, 2> current_A() const noexcept;
  /// The driver's 5 Hz "averaged speed" of the motor velocity [rad/s, motor side].
  std::array<double, 2> averaged_motor_velocity_rad_s() const noexcept;
  const models::ArmModel<double>& truth() const noexcept { return truth_; }

 private:
  models::ArmModel<double> truth_;
  ArmPlantOptions options_;
  double t_{0.0};
  std::array<double, 8> x_{};  ///< theta(2), dtheta(2), current(2), averaged motor speed(2)
  std::array<double, 2> command_{};
  double human_{0.0};
  std::unique_ptr<CvodesIntegrator> ode_;
};

}  // namespace axo::ident
