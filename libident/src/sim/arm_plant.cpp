#include "axo/ident/sim/arm_plant.hpp"

#include <stdexcept>

#include "axo/models/driver_velocity_filter.hpp"

namespace axo::ident {

models::ArmLinks with_hand_load(models::ArmLinks links, double load_kg) {
  if (!(load_kg >= 0)) throw std::invalid_argument("with_hand_load: load must be >= 0 kg");
  if (load_kg == 0) return links;
  auto& f = links.link[1];
  const double m = f.mass_kg + load_kg;
  const double c = (f.mass_kg * f.com_distance_m + load_kg * f.length_m) / m;
  f.inertia_com_kg_m2 += f.mass_kg * (f.com_distance_m - c) * (f.com_distance_m - c) +
                         load_kg * (f.length_m - c) * (f.length_m - c);
  f.mass_kg = m;
  f.com_distance_m = c;
  return links;
}

models::ArmModel<double> with_mismatch(models::ArmModel<double> a, double fraction) {
  if (!(fraction > -1.0)) throw std::invalid_argument("with_mismatch: fraction must be > -1");
  const double s = 1.0 + fraction;
  for (auto& l : a.links.link) {
    l.mass_kg *= s;
    l.inertia_com_kg_m2 *= s;
  }
  for (auto& j : a.joints) {
    j.inertia_motor_side_kg_m2 *= s;
    j.friction.viscous_Nm_s_per_rad *= s;
    j.friction.coulomb_Nm *= s;
  }
  return a;
}

models::ArmModel<double> with_mass_scale(models::ArmModel<double> a, double scale) {
  if (!(scale > 0)) throw std::invalid_argument("with_mass_scale: scale must be > 0");
  for (auto& l : a.links.link) {
    l.mass_kg *= scale;
    l.inertia_com_kg_m2 *= scale;
  }
  return a;
}

ArmPlant::ArmPlant(const models::ArmModel<double>& truth, const ArmState& initial,
                   const ArmPlantOptions& options)
    : truth_(truth), options_(options) {
  if (!(options.current_lag_s >= 0))
    throw std::invalid_argument("ArmPlant: current_lag_s must be >= 0");
  x_ = {initial.theta_rad[0],
        initial.theta_rad[1],
        initial.dtheta_rad_s[0],
        initial.dtheta_rad_s[1],
        0.0,
        0.0,
        truth.joints[0].gear_ratio * initial.dtheta_rad_s[0],
        truth.joints[1].gear_ratio * initial.dtheta_rad_s[1]};
  const double tau_f = models::driver_velocity_filter_time_constant_s();
  auto rhs = [this, tau_f](double, const double* y, double* dy) {
    using V = models::Vec2<double>;
    const V q(y[0], y[1]), dq(y[2], y[3]);
    V i;
    for (int j = 0; j < 2; ++j) {
      if (options_.current_lag_s > 0) {
        i(j) = y[4 + j];
        dy[4 + j] = (command_[j] - y[4 + j]) / options_.current_lag_s;
      } else {
        i(j) = command_[j];
        dy[4 + j] = 0.0;
      }
    }
    V tau = models::motor_torque_joint_side_Nm(truth_, i);
    tau(1) += human_;
    const V a = models::solve_2x2(models::arm_inertia_matrix(truth_, q),
                                  V(tau - models::arm_bias_Nm(truth_, q, dq)));
    dy[0] = y[2];
    dy[1] = y[3];
    dy[2] = a(0);
    dy[3] = a(1);
    for (int j = 0; j < 2; ++j)
      dy[6 + j] = models::driver_velocity_filter_derivative(
          y[6 + j], truth_.joints[j].gear_ratio * y[2 + j], tau_f);
  };
  ode_ = std::make_unique<CvodesIntegrator>(8, rhs, options.integrator);
}

ArmPlant::~ArmPlant() = default;

void ArmPlant::step(double dt, const std::array<double, 2>& command, double human) {
  if (!(dt > 0)) throw std::invalid_argument("ArmPlant::step: dt must be > 0");
  command_ = command;
  human_ = human;
  if (options_.current_lag_s <= 0) {
    x_[4] = command[0];
    x_[5] = command[1];
  }
  ode_->reset(t_, x_.data());  // the held inputs jump at each step
  ode_->advance(t_ + dt, x_.data());
  t_ += dt;
}

ArmState ArmPlant::state() const noexcept {
  ArmState s;
  s.theta_rad = {x_[0], x_[1]};
  s.dtheta_rad_s = {x_[2], x_[3]};
  return s;
}

std::array<double, 2> ArmPlant::current_A() const noexcept { return {x_[4], x_[5]}; }

std::array<double, 2> ArmPlant::averaged_motor_velocity_rad_s() const noexcept {
  return {x_[6], x_[7]};
}

}  // namespace axo::ident
